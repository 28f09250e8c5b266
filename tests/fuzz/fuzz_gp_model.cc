// libFuzzer target: the GP model reader (learning/gp_io.h), which reads a file: each
// input is written to a private temporary file first. Any input must load or throw
// learning::DataError / NumericalError.
#include <unistd.h>

#include <glog/logging.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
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
  static const std::string path = "/tmp/softdob_fuzz_gp_" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)softdob::learning::LoadGp(path);
  } catch (const softdob::learning::DataError&) {
  } catch (const softdob::learning::NumericalError&) {
  }
  return 0;
}
