// softdob_tune end to end: a tiny tuning job writes gains.yaml (read back by
// softdob_estimate --gains) and summary.json; bad input exits with status 2.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "estimation/gains_io.h"

namespace softdob {
namespace {

namespace fs = std::filesystem;

int RunBin(const std::string& bin, const std::string& args) {
  const std::string cmd = bin + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::string kModel = std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml";

TEST(TuneCli, TinyJobWritesGainsAndSummary) {
  const fs::path out = fs::temp_directory_path() / "softdob_tune_cli_test";
  fs::remove_all(out);
  ASSERT_EQ(RunBin(SOFTDOB_TUNE_BIN, "--model=" + kModel +
                                      " --scenarios=sim1:1 --heldout=sim1:1 --duration=20 "
                                      "--max_evals=4 --schedules=desensitize --out=" +
                                      out.string()),
            0);
  ASSERT_TRUE(fs::exists(out / "gains.yaml"));
  const GainScheduleParams g = ReadGainsFile((out / "gains.yaml").string());
  EXPECT_TRUE(g.desensitize);
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["search"]["evaluations"].get<int>(), 4);
  EXPECT_LE(j["objective_after"].get<double>(), j["objective_before"].get<double>());
  EXPECT_EQ(j["after"]["cases"].size(), 1u);
  EXPECT_TRUE(j["heldout"].contains("transient_error_ratio"));
  // The gains file drives softdob_estimate.
  const fs::path sim = out / "sim";
  ASSERT_EQ(RunBin(SOFTDOB_SIMULATE_BIN, "--scenario=sim1 --duration=4 --out=" + sim.string()), 0);
  ASSERT_EQ(RunBin(SOFTDOB_ESTIMATE_BIN, "--model=" + kModel + " --log=" + (sim / "log.csv").string() +
                                          " --gains=" + (out / "gains.yaml").string() +
                                          " --plots=false --out=" + (out / "est").string()),
            0);
  std::ifstream es(out / "est" / "summary.json");
  EXPECT_EQ(nlohmann::json::parse(es)["observer"].get<std::string>(), "gains");
}

TEST(TuneCli, BadInputExitsWithStatus2) {
  const std::string out = (fs::temp_directory_path() / "softdob_tune_cli_bad").string();
  EXPECT_EQ(RunBin(SOFTDOB_TUNE_BIN, "--model=" + kModel + " --scenarios=sim9:1 --out=" + out), 2);
  EXPECT_EQ(RunBin(SOFTDOB_TUNE_BIN, "--model=" + kModel + " --scenarios=sim1:1 --max_evals=1 --out=" + out), 2);
  EXPECT_EQ(RunBin(SOFTDOB_TUNE_BIN, "--model=/nonexistent.yaml --scenarios=sim1:1 --out=" + out), 2);
  EXPECT_EQ(RunBin(SOFTDOB_TUNE_BIN, "--model=" + kModel + " --scenarios=sim1:1 --schedules=fast --out=" + out), 2);
  EXPECT_EQ(RunBin(SOFTDOB_TUNE_BIN, "--scenarios=sim1:1 --out=" + out), 2);
  EXPECT_EQ(RunBin(SOFTDOB_ESTIMATE_BIN, "--model=" + kModel + " --log=x.csv --gains=/nonexistent.yaml --out=" + out), 2);
}

}  // namespace
}  // namespace softdob
