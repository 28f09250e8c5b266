#include "problems/internal/tool_main.h"

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "problems/errors.h"

namespace softdob {

namespace {

// gflags ends the process with status 1 on an unknown flag; a mistyped flag is bad input
// (status 2, like every other), so flags are checked against the registered names first.
// Returns the first unknown flag, or "".
std::string FirstUnknownFlag(int argc, char** argv) {
  std::vector<gflags::CommandLineFlagInfo> all;
  gflags::GetAllFlags(&all);
  std::set<std::string> names;
  std::set<std::string> bools;
  for (const auto& f : all) {
    names.insert(f.name);
    if (f.type == "bool") bools.insert(f.name);
  }
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--") break;  // gflags: the rest are positional arguments
    if (a.size() < 2 || a[0] != '-') continue;
    a = a.substr(a[1] == '-' ? 2 : 1);
    const std::string name = a.substr(0, a.find('='));
    if (names.count(name)) continue;
    if (name.rfind("no", 0) == 0 && bools.count(name.substr(2))) continue;
    return argv[i];
  }
  return "";
}

}  // namespace

int RunTool(int argc, char** argv, const char* name, const char* usage,
            const std::function<int()>& run) {
  gflags::SetUsageMessage(usage);
  if (const std::string bad = FirstUnknownFlag(argc, argv); !bad.empty()) {
    std::cerr << name << ": unknown flag '" << bad << "' (see " << name << " --help)\n";
    return 2;
  }
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  if (argc > 1) {
    std::cerr << name << ": unexpected argument '" << argv[1]
              << "' (flags are --name=value; see " << name << " --help)\n";
    return 2;
  }
  try {
    return run();
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  }
}

std::vector<std::string> SplitCommaList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace softdob
