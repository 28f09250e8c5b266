// libFuzzer target: the gains-file reader (estimation/gains_io.h). Any input must parse to
// valid gains or throw softdob::InputError; gains that parsed must round-trip exactly.
#include <glog/logging.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "estimation/gains_io.h"
#include "problems/errors.h"

// Warnings (e.g. "unknown key ignored") would be printed for most inputs: silence them so
// the log stays readable and the fuzzer is not slowed down by output.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  FLAGS_minloglevel = 2;  // errors and fatal only
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const softdob::GainScheduleParams g = softdob::ParseGains(text, "fuzz.yaml");
    std::string error;
    if (!g.IsValid(&error)) std::abort();  // the reader let invalid gains through
    const softdob::GainScheduleParams r =
        softdob::ParseGains(softdob::FormatGains(g), "roundtrip.yaml");
    if (softdob::FormatGains(r) != softdob::FormatGains(g)) std::abort();
  } catch (const softdob::InputError&) {
  }
  return 0;
}
