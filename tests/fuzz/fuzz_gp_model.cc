// libFuzzer target: the GP model reader (learning/gp_io.h). Each input is parsed from
// memory by ParseGp, the function LoadGp calls after reading the file (the file read
// itself is std::ifstream and is not fuzzed). Any input must load or throw
// learning::DataError / NumericalError.
#include <glog/logging.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "learning/errors.h"
#include "learning/gp_io.h"

// Warnings (e.g. "unknown key ignored") would be printed for most inputs: silence them so
// the log stays readable and the fuzzer is not slowed down by output.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  FLAGS_minloglevel = 2;  // errors and fatal only
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)softdob::learning::ParseGp(text, "fuzz.gp.yaml");
  } catch (const softdob::learning::DataError&) {
  } catch (const softdob::learning::NumericalError&) {
  }
  return 0;
}
