#ifndef SOFTDOB_PROBLEMS_INTERNAL_TOOL_MAIN_H_
#define SOFTDOB_PROBLEMS_INTERNAL_TOOL_MAIN_H_

// The shared main() of softdob's command-line jobs: sets the --help usage text, parses the
// gflags, starts glog on stderr, runs the job, and turns an InputError into its message on
// stderr ("NAME: FILE:LINE: FIELD: ...") and exit code 2. An unknown flag or a stray
// positional argument is bad input too (exit 2; gflags alone would exit with 1).

#include <functional>
#include <string>
#include <vector>

namespace softdob {

// name: the program name used in error messages; run: the job, returning its exit code.
int RunTool(int argc, char** argv, const char* name, const char* usage,
            const std::function<int()>& run);

// The items of a comma-separated flag value ("a.csv,b.csv"), empty items dropped.
std::vector<std::string> SplitCommaList(const std::string& s);

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_INTERNAL_TOOL_MAIN_H_
