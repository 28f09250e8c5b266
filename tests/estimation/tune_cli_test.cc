// softdob_tune end to end: a tiny tuning job writes gains.yaml (read back by
// softdob_estimate --gains) and summary.json; bad input exits with status 2.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimation/gains_io.h"
#include "estimation/internal/tuning.h"
#include "problems/model_io.h"

namespace softdob {
namespace {

namespace fs = std::filesystem;

int RunBin(const std::string& bin, const std::string& args) {
  const std::string cmd = bin + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::string kModel = std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml";

// The tool's sets rebuilt in the test (the CLI's defaults: no noise, u_max 0.08, load_max
// 0.3 N), with the objective's default weights, to recompute what summary.json reports.
TuningObjective CliObjective(const std::string& spec, uint64_t seed) {
  ScenarioSetOptions o;
  o.entries = ParseScenarioSpec(spec);
  o.seed = seed;
  o.duration = 20.0;
  std::vector<std::string> failures;
  std::vector<TuningCase> cases =
      SimulateCases(MakeTuningScenarios(ReadModelFile(kModel), o), 2, &failures);
  EXPECT_TRUE(failures.empty());
  return TuningObjective(std::move(cases), ObjectiveConfig(), PaperGains());
}

TEST(TuneCli, TinyJobWritesGainsAndSummary) {
  const fs::path out = fs::temp_directory_path() / "softdob_tune_cli_test";
  fs::remove_all(out);
  ASSERT_EQ(RunBin(SOFTDOB_TUNE_BIN, "--model=" + kModel +
                                      " --scenarios=sim1:1 --heldout=sim1:1 --duration=20 "
                                      "--max_evals=4 --global=GN_DIRECT_L "
                                      "--schedules=desensitize --out=" + out.string()),
            0);
  ASSERT_TRUE(fs::exists(out / "gains.yaml"));
  const GainScheduleParams g = ReadGainsFile((out / "gains.yaml").string());
  EXPECT_TRUE(g.desensitize);
  std::ifstream in(out / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["search"]["evaluations"].get<int>(), 4);
  EXPECT_EQ(j["after"]["cases"].size(), 1u);
  // The values, recomputed from the same sets (seeds 1 and 1001; objective values are
  // deterministic and thread-count independent, JSON and gains.yaml round-trip doubles).
  const TuningObjective train = CliObjective("sim1:1", 1);
  const double before = j["objective_before"].get<double>();
  const double after = j["objective_after"].get<double>();
  EXPECT_NEAR(before, train.Evaluate(PaperGains()).value, 1e-12 * before);
  EXPECT_NEAR(after, train.Evaluate(g).value, 1e-12 * after);
  // A real improvement, not after <= before (true for any search: the start is evaluated
  // first). Of the 4 evaluations the second is DIRECT's first point, the centre of the
  // log10 box: gamma0 = 10, p = 10, w = sqrt(0.1 * 100) = 3.16 (start: w = 10), which
  // scores ~9 % below the start here; the reported best must be at least that good.
  const GainSpace space = DefaultGainSpace(PaperGains());
  std::vector<double> centre;
  for (const auto& d : space.dims) centre.push_back(0.5 * (std::log10(d.lower) + std::log10(d.upper)));
  const double centre_value = train.Evaluate(space.FromVector(centre)).value;
  ASSERT_LT(centre_value, 0.95 * before);
  EXPECT_LE(after, centre_value * (1 + 1e-12));
  // The held-out ratio is tuned / reference transient error on the held-out set (seed
  // 1001), the tuned gains being those written to gains.yaml; they converge faster there
  // too (measured 0.79).
  const TuningObjective held = CliObjective("sim1:1", 1001);
  const double ratio = held.Evaluate(g).transient_error / held.reference().transient_error;
  EXPECT_NEAR(j["heldout"]["transient_error_ratio"].get<double>(), ratio, 1e-12 * ratio);
  EXPECT_NEAR(j["heldout"]["reference"]["transient_error_Ns"].get<double>(),
              held.reference().transient_error, 1e-12 * held.reference().transient_error);
  EXPECT_LT(ratio, 0.9);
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
