#ifndef SOFTDOB_TESTS_ESTIMATION_CLI_TEST_UTIL_H_
#define SOFTDOB_TESTS_ESTIMATION_CLI_TEST_UTIL_H_

// Helpers of the tests that run softdob's command-line tools: a per-test temporary folder,
// running a command with its exit code and stderr, reading a file.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace softdob::testing {

struct CommandResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out, err;
};

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `command` through the shell with stdout and stderr to files in dir.
inline CommandResult RunCommand(const std::string& command, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "cmd_stdout.txt", err = dir / "cmd_stderr.txt";
  const std::string cmd = command + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

// A fresh folder per test, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("softdob_") + info->test_suite_name() + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);  // kept for a failed test
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

inline std::string SourcePath(const std::string& relative) {
  return std::string(SOFTDOB_SOURCE_DIR) + "/" + relative;
}

}  // namespace softdob::testing

#endif  // SOFTDOB_TESTS_ESTIMATION_CLI_TEST_UTIL_H_
