// libFuzzer target: the CSV time-series reader (problems/csv_table.h). Any input must
// either parse or throw softdob::InputError; anything else (crash, sanitizer report,
// CHECK failure, other exception) is a bug.
#include <glog/logging.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "problems/csv_table.h"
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
    const softdob::CsvTable t = softdob::ParseCsv(text, "fuzz.csv", 0);
    if (t.ColumnIndex("t") >= 0) softdob::CheckStrictlyIncreasing(t, "t");
    (void)t.Columns("q");
  } catch (const softdob::InputError&) {
  }
  return 0;
}
