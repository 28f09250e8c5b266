// libFuzzer target: the motion-capture readers (problems/mocap_import.h), Motive exports
// and frames CSVs, and the dropped-frame filling after them. Any input must either parse
// or throw softdob::InputError; anything else (crash, sanitizer report, CHECK failure,
// other exception) is a bug.
#include <glog/logging.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "problems/errors.h"
#include "problems/mocap_import.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  FLAGS_minloglevel = 2;  // errors and fatal only (the version warning of most inputs)
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const softdob::RigidBodyMap map{"base", {"tip"}};
  try {
    softdob::FrameRecording r = softdob::ParseMotiveCsv(text, "fuzz.csv", map);
    softdob::FillDroppedFrames(0.05, &r);
  } catch (const softdob::InputError&) {
  }
  try {
    softdob::FrameRecording r = softdob::ParseFramesCsv(text, "fuzz.csv", 1);
    softdob::FillDroppedFrames(0.05, &r);
  } catch (const softdob::InputError&) {
  }
  return 0;
}
