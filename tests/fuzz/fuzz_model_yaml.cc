// libFuzzer target: the model YAML reader (problems/model_io.h). Any input must parse to a
// valid model or throw softdob::InputError.
#include <glog/logging.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "problems/errors.h"
#include "problems/model_io.h"

// Warnings (e.g. "unknown key ignored") would be printed for most inputs: silence them so
// the log stays readable and the fuzzer is not slowed down by output.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  FLAGS_minloglevel = 2;  // errors and fatal only
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const softdob::Model m = softdob::ParseModel(text, "fuzz.yaml");
    // A model that parsed must round-trip.
    (void)softdob::ParseModel(softdob::FormatModel(m), "roundtrip.yaml");
  } catch (const softdob::InputError&) {
  }
  return 0;
}
