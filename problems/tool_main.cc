#include "problems/tool_main.h"

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <iostream>

#include "problems/errors.h"

namespace softdob {

int RunTool(int argc, char** argv, const char* name, const char* usage,
            const std::function<int()>& run) {
  gflags::SetUsageMessage(usage);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  try {
    return run();
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
}

}  // namespace softdob
