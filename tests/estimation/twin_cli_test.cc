// End-to-end tests of softdob_twin (the paper arm's digital twin through the lab protocol):
// the logs have the documented columns and numbers, the seeds make runs reproducible and
// only what they seed changes, and bad flags exit 2 naming the flag.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "problems/csv_table.h"
#include "problems/model_io.h"
#include "tests/estimation/cli_test_util.h"

namespace softdob {
namespace {

using testing::CommandResult;
using testing::ReadText;
using testing::RunCommand;

// One random-pressure hold of 2 s (the cheapest run: ~0.2 s) and, with calibration, a
// second run of one 2 s hold.
const char kShort[] = " --experiments=held_out --held_out_holds=1 --hold_time=2";
const char kTwoRuns[] =
    " --experiments=held_out,calibration --held_out_holds=1 --hold_time=2 --calibration_holds=1"
    " --calibration_hold_time=2";

class TwinCliTest : public testing::CliTest {
 protected:
  CommandResult Twin(const std::string& out, const std::string& args) {
    return RunCommand(std::string(SOFTDOB_TWIN_BIN) + " --out=" + Path(out) + " " + args, dir_);
  }
  std::string Log(const std::string& out, const std::string& run = "held_out") const {
    return Path(out + "/" + run + "_log.csv");
  }
};

TEST_F(TwinCliTest, LogHasTheDocumentedColumnsAndNumbers) {
  const CommandResult r = Twin("a", std::string(kShort) + " --threads=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable log = ReadCsv(Log("a"));
  // Catches a column renamed, dropped, reordered or added (the estimators read them by name,
  // users' scripts by position).
  std::vector<std::string> cols = {"t"};
  for (int i = 0; i < 9; ++i) cols.push_back("q" + std::to_string(i));
  for (int i = 0; i < 12; ++i) cols.push_back("u" + std::to_string(i));
  for (const char* p : {"f_ext", "p_ext"}) {
    for (int i = 0; i < 3; ++i) cols.push_back(p + std::to_string(i));
  }
  for (int i = 0; i < 9; ++i) cols.push_back("q_clean" + std::to_string(i));
  EXPECT_EQ(log.columns, cols);
  // 100 Hz from 0 to the hold's 2 s (catches a wrong sample rate or duration).
  const Eigen::VectorXd t = log.Column("t");
  ASSERT_EQ(t.size(), 201);
  for (Eigen::Index k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], 0.01 * k, 1e-9) << k;
  // summary.json describes that run (catches samples/duration/log name not matching).
  const nlohmann::json j = nlohmann::json::parse(ReadText(Path("a/summary.json")));
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_EQ(j["runs"][0]["name"], "held_out");
  EXPECT_EQ(j["runs"][0]["log"], "held_out_log.csv");
  EXPECT_EQ(j["runs"][0]["ok"], true);
  EXPECT_EQ(j["runs"][0]["samples"], 201);
  EXPECT_EQ(j["runs"][0]["duration_s"], 2.0);
  EXPECT_EQ(j["model"], "model.yaml");
  // The nominal model the observers use: the paper's arm, 3 segments with elongation and
  // 4 chambers each (catches the truth written instead, or a wrong model).
  const Model m = ReadModelFile(Path("a/model.yaml"));
  EXPECT_EQ(m.num_segments(), 3);
  EXPECT_EQ(m.nq(), 9);
  EXPECT_EQ(m.nu(), 12);
  // A contact-free hold: no external force (catches a probe left on).
  EXPECT_EQ(log.Columns("f_ext").cwiseAbs().maxCoeff(), 0.0);
  // One hold: u constant after the first sample, and some chamber pressurised (catches
  // the program not applied, or changing inside a hold).
  const Eigen::MatrixXd u = log.Columns("u");
  EXPECT_GT(u.row(t.size() - 1).maxCoeff(), 1e3);  // Pa
  for (Eigen::Index k = 1; k < u.rows(); ++k) {
    EXPECT_EQ(u.row(k), u.row(t.size() - 1)) << "row " << k;
  }
  // The motion-capture noise: q - q_clean of the documented size (0.2 mm positions, 0.2 deg
  // rotations give curvature-coordinate noise of ~1e-4..1e-3 m). Catches q written without
  // noise or q_clean with it.
  const Eigen::MatrixXd noise = log.Columns("q") - log.Columns("q_clean");
  const double rms = std::sqrt(noise.squaredNorm() / noise.size());
  std::cout << "mocap noise rms " << rms << " m\n";
  EXPECT_GT(rms, 1e-5);
  EXPECT_LT(rms, 3e-3);
}

// What a lab records (the tracker's Motive export, the controller's log of u) imported by
// softdob_frames is the twin's own log: q within 1e-6 m (the export's 6 decimals of mm and of
// the quaternion, ~1e-9 m and ~1e-6 rad, against mocap noise of ~1e-4 m), t within Motive's
// 1e-6 s and u exactly (catches a frame written before its noise, a wrong frame order or base placement, a
// quaternion convention, and a controller log a sample off).
TEST_F(TwinCliTest, ItsMotiveExportAndControllerLogImportToItsLog) {
  ASSERT_EQ(Twin("a", std::string(kShort) + " --threads=1").exit_code, 0);
  const CommandResult r = RunCommand(
      std::string(SOFTDOB_FRAMES_BIN) + " --model=" + Path("a/model.yaml") + " --input=" +
          Path("a/held_out_motive.csv") + " --format=motive --rigid_bodies=" +
          Path("a/rigid_bodies.yaml") + " --inputs=" + Path("a/held_out_inputs.csv") +
          " --plots=false --out=" + Path("imported"),
      dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable log = ReadCsv(Log("a")), imported = ReadCsv(Path("imported/log.csv"));
  ASSERT_EQ(imported.rows(), log.rows());
  EXPECT_LT((imported.Column("t") - log.Column("t")).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(imported.Columns("u"), log.Columns("u"));
  const double q_error = (imported.Columns("q") - log.Columns("q")).cwiseAbs().maxCoeff();
  EXPECT_LT(q_error, 1e-6);
  const double noise = (log.Columns("q") - log.Columns("q_clean")).cwiseAbs().maxCoeff();
  EXPECT_GT(noise, 100 * q_error);
}

TEST_F(TwinCliTest, NominalTruthHasNoNoise) {
  const CommandResult r = Twin("n", std::string(kShort) + " --nominal_truth --threads=1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CsvTable log = ReadCsv(Log("n"));
  // --nominal_truth: no motion-capture noise, q is the truth (catches the flag ignored).
  EXPECT_EQ(log.Columns("q"), log.Columns("q_clean"));
}

TEST_F(TwinCliTest, SeedsReproduceAndChangeOnlyWhatTheySeed) {
  ASSERT_EQ(Twin("a", std::string(kTwoRuns) + " --threads=1").exit_code, 0);
  ASSERT_EQ(Twin("b", std::string(kTwoRuns) + " --threads=2").exit_code, 0);
  // Same seeds, twice (and on 2 threads, runs finishing in another order): the same bytes.
  // Catches an unseeded or time-seeded generator, or one shared between the runs.
  for (const char* run : {"held_out", "calibration"}) {
    EXPECT_EQ(ReadText(Log("a", run)), ReadText(Log("b", run))) << run;
  }
  EXPECT_EQ(ReadText(Path("a/model.yaml")), ReadText(Path("b/model.yaml")));
  const CsvTable a = ReadCsv(Log("a"));
  // Another motion-capture seed: other q, the same truth and inputs (catches the seed
  // ignored, or seeding the truth too).
  ASSERT_EQ(Twin("mocap", std::string(kShort) + " --mocap_seed=2 --threads=1").exit_code, 0);
  const CsvTable m = ReadCsv(Log("mocap"));
  EXPECT_GT((m.Columns("q") - a.Columns("q")).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_EQ(m.Columns("q_clean"), a.Columns("q_clean"));
  EXPECT_EQ(m.Columns("u"), a.Columns("u"));
  // Another twin seed (the chamber-gain errors): another truth for the same inputs.
  ASSERT_EQ(Twin("twin", std::string(kShort) + " --twin_seed=2 --threads=1").exit_code, 0);
  const CsvTable w = ReadCsv(Log("twin"));
  EXPECT_EQ(w.Columns("u"), a.Columns("u"));
  EXPECT_GT((w.Columns("q_clean") - a.Columns("q_clean")).cwiseAbs().maxCoeff(), 1e-6);
  // Another held-out seed: other pressures (catches --held_out_seed ignored).
  ASSERT_EQ(Twin("held", std::string(kShort) + " --held_out_seed=8 --threads=1").exit_code, 0);
  EXPECT_GT((ReadCsv(Log("held")).Columns("u") - a.Columns("u")).cwiseAbs().maxCoeff(), 1.0);
}

TEST_F(TwinCliTest, BadFlagsExit2NamingTheFlag) {
  struct Case {
    std::string args, needle;
  };
  for (const Case& c : {Case{"--experiments=walk", "walk"}, Case{"--pole_sets=0", "--pole_sets"},
                        Case{"--hold_time=0", "--hold_time"},
                        Case{"--calibration_seed=7 --held_out_seed=7", "--calibration_seed"},
                        Case{"--threads=0", "--threads"}, Case{"--bogus_flag=1", "bogus_flag"}}) {
    const CommandResult r = Twin("bad", c.args);
    // Catches a bad flag that is run anyway (0), crashes (-1/134) or exits 1 (gflags).
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(Path("bad/summary.json"))) << c.args;
  }
  const CommandResult r =
      RunCommand(std::string(SOFTDOB_TWIN_BIN) + " --experiments=held_out", dir_);  // no --out
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace softdob
