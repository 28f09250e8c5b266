// softdob_identify end to end: model.yaml readable by ReadModelFile, summary.json with every
// parameter, exit 2 on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "model_two_logs.h"
#include "problems/csv_table.h"
#include "problems/model_io.h"
#include "problems/scenarios.h"
#include "problems/signals.h"
#include "problems/simulator.h"

namespace softdob {
namespace {

int RunTool(const std::string& args) {
  const std::string cmd = std::string(SOFTDOB_IDENTIFY_BIN) + " " + args + " >" +
                          ::testing::TempDir() + "/ident_cli.out 2>&1";
  const int rc = std::system(cmd.c_str());
  return WEXITSTATUS(rc);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Runs the tool with stdout and stderr to separate files; returns the exit code.
int RunToolSplit(const std::string& args, std::string* out, std::string* err) {
  const std::string o = ::testing::TempDir() + "/ident_cli_split.out";
  const std::string e = ::testing::TempDir() + "/ident_cli_split.err";
  const std::string cmd = std::string(SOFTDOB_IDENTIFY_BIN) + " " + args + " >" + o + " 2>" + e;
  const int rc = std::system(cmd.c_str());
  *out = ReadFile(o);
  *err = ReadFile(e);
  return WEXITSTATUS(rc);
}

int CountLines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// The iteration tables Ceres prints with --verbose (stdout), in order: per table the rows'
// (iteration, tr_ratio). Without priors the first table is the statics stage's solve.
std::vector<std::vector<std::pair<int, double>>> CeresTables(const std::string& out) {
  std::vector<std::vector<std::pair<int, double>>> tables;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("iter ", 0) == 0 && line.find("tr_ratio") != std::string::npos) {
      tables.emplace_back();
      continue;
    }
    std::istringstream f(line);
    int iter = 0;
    double cost = 0, change = 0, gradient = 0, step = 0, ratio = 0;
    if (!tables.empty() && f >> iter >> cost >> change >> gradient >> step >> ratio) {
      tables.back().emplace_back(iter, ratio);
    }
  }
  return tables;
}

// Ceres' unsuccessful steps of one table, counted by its own rule: a step is accepted when
// its tr_ratio (the relative decrease) exceeds min_relative_decrease, 1e-3 by default (not
// set in identify.cc); iteration 0 is the start, not a step.
int UnsuccessfulSteps(const std::vector<std::pair<int, double>>& table) {
  int n = 0;
  for (const auto& [iter, ratio] : table) n += iter > 0 && !(ratio > 1e-3);
  return n;
}

TEST(IdentifyCli, WritesModelAndSummary) {
  // Tiny masses: the real-mass hanging arm swings for tens of seconds after each step.
  Model init = MakePaperSimulationModel();
  for (auto& seg : init.segments) seg.mass = 1e-6;
  init.damping = 0.3 * Eigen::MatrixXd::Identity(6, 6);
  Model truth = init;
  truth.stiffness.diagonal() << 3.0, 4.0, 5.0, 3.5, 4.5, 2.5;
  Scenario sc;
  sc.model = truth;
  std::vector<double> times = {0.0, 6.0, 12.0, 18.0};
  std::vector<Eigen::VectorXd> values;
  for (int s = 0; s < 4; ++s) {
    values.push_back(0.3 * Eigen::VectorXd::LinSpaced(6, 0.01 * (s + 1), -0.04 + 0.02 * s));
  }
  sc.input = SequenceSignal(times, values);
  sc.breakpoints = times;
  sc.options.duration = 24.0;
  const SimulationLog log = Simulate(sc);
  ASSERT_TRUE(log.ok);
  const std::string dir = ::testing::TempDir() + "/ident_cli";
  const std::string csv = ::testing::TempDir() + "/ident_cli_log.csv";
  WriteCsv(csv, LogColumns(6, 6), LogTable(log));
  const std::string model = ::testing::TempDir() + "/ident_cli_init.yaml";
  WriteModelFile(model, init);
  const std::string args = "--model=" + model + " --logs=" + csv + " --out=" + dir +
                           " --rest_threshold=1e-8 --transients=false";
  std::string out, err;
  ASSERT_EQ(RunToolSplit(args + " --verbose", &out, &err), 0) << err;
  const Model id = ReadModelFile(dir + "/model.yaml");
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(id.stiffness(i, i), truth.stiffness(i, i), 1e-5 * truth.stiffness(i, i));
  }
  std::ifstream f(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_EQ(j["parameters"].size(), 6u);
  EXPECT_TRUE(j["parameters"][0].contains("std_error"));
  // The sandwich error (6 rest phases: a number) and the default consistency check (the
  // log's halves: each parameter's two values).
  EXPECT_TRUE(j["parameters"][0]["std_error_sandwich"].is_number()) << j["parameters"][0];
  EXPECT_EQ(j["stages"][0]["sandwich_groups"].get<int>(), 4);
  // iterations and rejected_steps are the statics solve's, as Ceres' own table records
  // them (catches another count written, e.g. the successful steps, or a constant): from
  // this start (stiffness 3 for 2.5-5) every step is accepted, 0 rejected.
  const auto tables = CeresTables(out);
  ASSERT_GE(tables.size(), 1u) << out;
  EXPECT_EQ(j["stages"][0]["iterations"].get<int>(), tables[0].back().first) << out;
  EXPECT_EQ(j["stages"][0]["rejected_steps"].get<int>(), UnsuccessfulSteps(tables[0])) << out;
  EXPECT_EQ(j["stages"][0]["rejected_steps"].get<int>(), 0) << out;
  EXPECT_TRUE(j["consistency_groups"].is_string());
  EXPECT_EQ(j["parameters"][0]["consistency"]["group_values"].size(), 2u) << j["parameters"][0];
  EXPECT_LT(j["stages"][0]["rms_after"].get<double>(), j["stages"][0]["rms_before"].get<double>());
  EXPECT_TRUE(j.contains("warnings"));
  EXPECT_TRUE(j["parameters"][0]["prior"].is_null());
  // With a prior on every parameter (--prior_sd): listed per parameter.
  ASSERT_EQ(RunTool("--model=" + model + " --logs=" + csv + " --out=" + dir +
                    " --rest_threshold=1e-8 --transients=false --prior_sd=0.3"),
            0);
  std::ifstream f2(dir + "/summary.json");
  const nlohmann::json j2 = nlohmann::json::parse(f2);
  EXPECT_EQ(j2["options"]["prior_default_sd"].get<double>(), 0.3);
  EXPECT_EQ(j2["parameters"][0]["prior"]["sd"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(j2["parameters"][0]["prior"]["value"].get<double>(), init.stiffness(0, 0));
  // A start 60-120x too stiff (300 for 2.5-5): the first Gauss-Newton steps in ln k
  // overshoot and Ceres rejects them (6 measured) before converging to the truth. The
  // count is > 0 and Ceres' own (catches a count that is always 0).
  Model far = init;
  far.stiffness = 300.0 * Eigen::MatrixXd::Identity(6, 6);
  const std::string far_model = ::testing::TempDir() + "/ident_cli_far.yaml";
  WriteModelFile(far_model, far);
  ASSERT_EQ(RunToolSplit("--model=" + far_model + " --logs=" + csv + " --out=" + dir +
                             " --rest_threshold=1e-8 --transients=false --verbose",
                         &out, &err),
            0)
      << err;
  std::ifstream f3(dir + "/summary.json");
  const nlohmann::json j3 = nlohmann::json::parse(f3);
  const auto far_tables = CeresTables(out);
  ASSERT_GE(far_tables.size(), 1u) << out;
  EXPECT_EQ(j3["stages"][0]["iterations"].get<int>(), far_tables[0].back().first) << out;
  EXPECT_EQ(j3["stages"][0]["rejected_steps"].get<int>(), UnsuccessfulSteps(far_tables[0])) << out;
  EXPECT_GT(j3["stages"][0]["rejected_steps"].get<int>(), 0) << out;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(ReadModelFile(dir + "/model.yaml").stiffness(i, i), truth.stiffness(i, i),
                1e-5 * truth.stiffness(i, i));
  }
}

// A full-dynamics damping fit whose simulated transients diverge (2 RK4 substeps per
// sample where the paper robot's fastest mode needs hundreds): Ceres cannot evaluate the
// problem after the solve; the tool exits 2 naming --substeps (it segfaulted reading the
// Jacobian Ceres had not filled).
TEST(IdentifyCli, DivergedFullDynamicsIsBadInputNotACrash) {
  Model truth = MakePaperSimulationModel();
  Scenario sc;
  sc.model = truth;
  std::vector<double> times = {0.0, 3.0};
  std::vector<Eigen::VectorXd> values = {Eigen::VectorXd::Constant(6, 0.01),
                                         Eigen::VectorXd::Constant(6, -0.01)};
  sc.input = SequenceSignal(times, values);
  sc.breakpoints = times;
  sc.options.duration = 6.0;
  const SimulationLog log = Simulate(sc);
  ASSERT_TRUE(log.ok);
  const std::string csv = ::testing::TempDir() + "/ident_cli_diverge.csv";
  WriteCsv(csv, LogColumns(6, 6), LogTable(log));
  const std::string model = ::testing::TempDir() + "/ident_cli_diverge.yaml";
  WriteModelFile(model, truth);
  EXPECT_EQ(RunTool("--model=" + model + " --logs=" + csv + " --out=" + ::testing::TempDir() +
                    "/ident_cli_diverge --full_dynamics --substeps=2 --transient_window=1 "
                    "--rest_threshold=5e-2"),
            2);
  std::ifstream out(::testing::TempDir() + "/ident_cli.out");
  std::stringstream ss;
  ss << out.rdbuf();
  EXPECT_NE(ss.str().find("--substeps"), std::string::npos) << ss.str();
}

// Quiet by default: a noisy model-(2) log (0.1 mm), an initial model whose damping is
// 1/300 of the truth, so that its simulated transients diverge (the stage's rms_before)
// and so do the damping fit's trial steps towards it. Before residuals.h's finiteness
// check, Ceres printed an "Error in evaluating the ResidualBlock" table (23 lines of
// stderr) and the job exited 2 ("the residuals could not be evaluated"). Now: exit 0,
// default stderr one progress line per stage and the warnings (under 100 lines), no Ceres
// table, no Ceres iteration output on stdout; --verbose adds Ceres' per-iteration lines.
TEST(IdentifyCli, QuietByDefaultVerboseOnRequest) {
  const Model truth = test::TruthModel(1e-6);
  const std::vector<Eigen::VectorXd> inputs = test::StepInputs();
  const std::string csv = ::testing::TempDir() + "/ident_cli_quiet.csv";
  {
    const IdentLog log = test::ToIdentLog(test::IntegrateModelTwo(truth, inputs, 3.0, 16), 1e-4, 9);
    Eigen::MatrixXd table(log.samples(), 13);
    table << log.t, log.q, log.u;
    std::vector<std::string> cols = {"t"};
    for (int i = 0; i < 6; ++i) cols.push_back("q" + std::to_string(i));
    for (int i = 0; i < 6; ++i) cols.push_back("u" + std::to_string(i));
    WriteCsv(csv, cols, table);
  }
  Model init = truth;
  init.stiffness = 3.0 * Eigen::MatrixXd::Identity(6, 6);
  init.damping = 1e-3 * Eigen::MatrixXd::Identity(6, 6);
  const std::string model = ::testing::TempDir() + "/ident_cli_quiet.yaml";
  WriteModelFile(model, init);
  const std::string args = "--model=" + model + " --logs=" + csv + " --out=" +
                           ::testing::TempDir() + "/ident_cli_quiet --rest_threshold=1e-3";
  std::string out, err;
  ASSERT_EQ(RunToolSplit(args, &out, &err), 0) << err;
  std::cout << "default stderr (" << CountLines(err) << " lines):\n" << err;
  EXPECT_LT(CountLines(err), 100);
  EXPECT_EQ(err.find("Error in evaluating the ResidualBlock"), std::string::npos);
  EXPECT_NE(err.find("statics:"), std::string::npos) << err;
  EXPECT_NE(err.find("damping:"), std::string::npos) << err;
  EXPECT_EQ(out.find("cost_change"), std::string::npos) << out;
  std::string vout, verr;
  ASSERT_EQ(RunToolSplit(args + " --verbose", &vout, &verr), 0) << verr;
  EXPECT_NE(vout.find("cost_change"), std::string::npos) << vout;  // Ceres' iteration table
}

TEST(IdentifyCli, BadInputExitsWithTwo) {
  const std::string model = std::string(SOFTDOB_SOURCE_DIR) + "/data/models/paper_simulation.yaml";
  const std::string dir = ::testing::TempDir() + "/ident_cli_bad";
  EXPECT_EQ(RunTool("--model=" + model + " --logs=/nonexistent.csv --out=" + dir), 2);
  const std::string csv = ::testing::TempDir() + "/ident_cli_bad.csv";
  {
    std::ofstream o(csv);
    o << "t,q0,q1,u0,u1\n0,0,0,0,0\n";
  }
  EXPECT_EQ(RunTool("--model=" + model + " --logs=" + csv + " --out=" + dir), 2);
  EXPECT_EQ(RunTool("--logs=" + csv + " --out=" + dir), 2);
  // A mistyped flag and a stray argument are bad input too (gflags alone exits with 1).
  EXPECT_EQ(RunTool("--model=" + model + " --log=" + csv + " --out=" + dir), 2);
  EXPECT_EQ(RunTool("--model=" + model + " --logs=" + csv + " --out=" + dir + " extra"), 2);
  // A 2 s hole in a 100 Hz log: rejected by the default --max_gap = 1 s, with the line.
  const std::string gap = ::testing::TempDir() + "/ident_cli_gap.csv";
  {
    std::ofstream o(gap);
    o << "t,q0,q1,q2,q3,q4,q5,u0,u1,u2,u3,u4,u5\n";
    for (int k = 0; k < 40; ++k) {
      const double t = 0.01 * k + (k >= 20 ? 2.0 : 0.0);
      o << t << ",0,0,0,0,0,0,0,0,0,0,0,0\n";
    }
  }
  EXPECT_EQ(RunTool("--model=" + model + " --logs=" + gap + " --out=" + dir), 2);
  auto output = []() {
    std::ifstream out(::testing::TempDir() + "/ident_cli.out");
    std::stringstream ss;
    ss << out.rdbuf();
    return ss.str();
  };
  EXPECT_NE(output().find("ident_cli_gap.csv:22: t: gap of 2.01 s"), std::string::npos)
      << output();
  // A bad prior in the model file: its field, with the file.
  const std::string bad_prior = ::testing::TempDir() + "/ident_cli_bad_prior.yaml";
  {
    std::ifstream in(model);
    std::stringstream text;
    text << in.rdbuf();
    std::ofstream o(bad_prior);
    o << text.str() << "\nidentification:\n  priors:\n    stiffness.q0: {sd: -1}\n";
  }
  EXPECT_EQ(RunTool("--model=" + bad_prior + " --logs=" + gap + " --out=" + dir), 2);
  EXPECT_NE(output().find("ident_cli_bad_prior.yaml:"), std::string::npos) << output();
  EXPECT_NE(output().find("identification.priors.stiffness.q0.sd: must be > 0"),
            std::string::npos)
      << output();
}

}  // namespace
}  // namespace softdob
