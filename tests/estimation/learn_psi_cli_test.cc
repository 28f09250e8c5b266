// End-to-end tests of softdob_learn_psi (Algorithm 1 over a training log): its outputs
// carry the steady states it found and a GP that reproduces them; bad input exits 2 naming
// the file or flag; a failed hyperparameter fit exits 3; fewer than 2 steady states exit 4.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "learning/gp_io.h"
#include "learning/predict_workspace.h"
#include "problems/csv_table.h"
#include "tests/estimation/cli_test_util.h"

namespace softdob {
namespace {

using testing::CommandResult;
using testing::RunCommand;
using testing::SourcePath;

class LearnPsiCliTest : public testing::CliTest {
 protected:
  CommandResult Learn(const std::string& args) {
    return RunCommand(std::string(SOFTDOB_LEARN_PSI_BIN) + " " + args, dir_);
  }
  // A short contact-free twin log: 3 random-pressure holds of 6 s (100 Hz, mocap noise).
  void MakeTwinLog() {
    const CommandResult r = RunCommand(std::string(SOFTDOB_TWIN_BIN) +
                                           " --experiments=held_out --held_out_holds=3 "
                                           "--hold_time=6 --threads=1 --out=" + Path("twin"),
                                       dir_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  // A 6-DOF log (the paper's simulation model, paired torques) with q and u given per row.
  void WriteLog(const std::string& name, int rows, double dt,
                const std::function<void(int, Eigen::Ref<Eigen::RowVectorXd>)>& fill) {
    std::vector<std::string> cols = {"t"};
    for (const char* p : {"q", "u"}) {
      for (int a = 0; a < 6; ++a) cols.push_back(p + std::to_string(a));
    }
    Eigen::MatrixXd d(rows, 13);
    for (int k = 0; k < rows; ++k) {
      d(k, 0) = k * dt;
      Eigen::RowVectorXd qu(12);
      fill(k, qu);
      d.row(k).tail(12) = qu;
    }
    WriteCsv(Path(name), cols, d);
  }
  const std::string sim_model_ = SourcePath("data/models/paper_simulation.yaml");
};

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(testing::ReadText(path));
}

TEST_F(LearnPsiCliTest, OutputsCarryTheSteadyStatesAndTheGpReproducesThem) {
  MakeTwinLog();
  const std::string log = Path("twin/held_out_log.csv");
  const CommandResult r = Learn("--model=" + Path("twin/model.yaml") + " --log=" + log +
                                " --gamma0=1 --eps=1e-3 --filter=0.5 --dwell=1 --gp_input=u"
                                " --out=" + Path("psi"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // summary.json: the documented keys (catches a key renamed or dropped) and the settings.
  const nlohmann::json j = ReadJson(Path("psi/summary.json"));
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"model", "log", "gamma0_per_s", "eps_m_per_s", "eps_from_data", "dwell_s",
                                         "qhat_dot_filter_s", "u_tolerance", "u_tolerance_from_data", "gp_input",
                                         "gp_u_scale", "gp_u_scale_from_data", "q_noise_sd_m", "holds", "samples", "sample_times_s",
                                         "rejected_rows", "fit", "fit_success", "wall_seconds"}));
  EXPECT_EQ(j["gamma0_per_s"], 1.0);
  EXPECT_EQ(j["eps_m_per_s"], 1e-3);
  EXPECT_EQ(j["dwell_s"], 1.0);
  EXPECT_EQ(j["gp_input"], "u");
  EXPECT_EQ(j["fit_success"], true);
  EXPECT_EQ(j["rejected_rows"], 0);
  // The u scale from the data (--gp_u_scale unset): 1 / the largest range of a u
  // coordinate over the log, recorded in summary.json and gp.yaml.
  const CsvTable in = ReadCsv(log);
  const Eigen::MatrixXd u = in.Columns("u");
  const double range = (u.colwise().maxCoeff() - u.colwise().minCoeff()).maxCoeff();
  ASSERT_GT(range, 0.0);
  const double u_scale = j["gp_u_scale"].get<double>();
  EXPECT_DOUBLE_EQ(u_scale, 1.0 / range);
  EXPECT_EQ(j["gp_u_scale_from_data"], true);
  learning::GpInputRecord record;
  learning::LoadGp(Path("psi/gp.yaml"), 12, 9, &record);
  EXPECT_EQ(record.kind, "u");
  EXPECT_EQ(record.scale, std::vector<double>(12, u_scale));
  // samples.csv: t, x0..x11 (the GP input, u_scale u), y0..y8 (tau_hat + Psi_hat).
  const CsvTable s = ReadCsv(Path("psi/samples.csv"));
  std::vector<std::string> cols = {"t"};
  for (int i = 0; i < 12; ++i) cols.push_back("x" + std::to_string(i));
  for (int i = 0; i < 9; ++i) cols.push_back("y" + std::to_string(i));
  EXPECT_EQ(s.columns, cols);
  const int n = s.rows();
  // One sample per hold (--appends_per_hold=1, 3 holds of 6 s that settle at gamma0 = 1):
  // catches the steady-state test firing more than once per hold or missing a hold.
  EXPECT_EQ(n, 3);
  EXPECT_EQ(j["samples"], n);
  // The per-hold diagnostic: the holds with a sample are "steady" and hold all n samples
  // (catches holds split differently from the trainer's, or samples counted twice).
  int steady = 0, appended = 0;
  for (const auto& h : j["holds"]) {
    appended += h["appended"].get<int>();
    if (h["steady"].get<bool>()) {
      ++steady;
      EXPECT_EQ(h["reason"], "steady");
      EXPECT_LT(h["qhat_dot_min_m_per_s"].get<double>(), 1e-3);  // below --eps
      EXPECT_GE(h["longest_quiet_s"].get<double>(), 1.0 - 0.01);   // the dwell, one row
    }
  }
  EXPECT_EQ(steady, 3);
  EXPECT_EQ(appended, n);
  ASSERT_EQ(j["sample_times_s"].size(), static_cast<size_t>(n));
  // Each sample is a log row: its time is sample_times_s[i] and x = u_scale u of that row,
  // taken after the dwell (>= 1 s into its hold). Catches samples.csv and summary.json
  // disagreeing, a stale u in x, or a scale other than the recorded one.
  const Eigen::VectorXd t = in.Column("t");
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(s.data(i, 0), j["sample_times_s"][i].get<double>());
    int k = 0;
    while (k < t.size() && t[k] < s.data(i, 0)) ++k;
    ASSERT_LT(k, t.size());
    ASSERT_EQ(t[k], s.data(i, 0)) << "sample " << i << " is not at a log time";
    const Eigen::VectorXd x = s.data.row(i).segment(1, 12).transpose();
    EXPECT_LT((x - u_scale * u.row(k).transpose()).norm(), 1e-12 * x.norm()) << "sample " << i;
    EXPECT_GE(std::fmod(t[k], 6.0), 1.0 - 1e-9) << "sample " << i << " before its dwell";
  }
  // gp.yaml reproduces its training targets within its noise: |mean(x_i) - y_i| <=
  // 3 sigma_noise per output, and well inside the targets' spread (a GP whose noise
  // swallowed the data would pass the first check only). Catches a GP saved before its
  // final refit or with the samples' x and y misaligned.
  const learning::MultiOutputGp gp = learning::LoadGp(Path("psi/gp.yaml"), 12, 9);
  learning::PredictWorkspace ws;
  Eigen::VectorXd mean, var, var_noise;
  double max_residual = 0.0, max_target = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd x = s.data.row(i).segment(1, 12).transpose();
    const Eigen::VectorXd y = s.data.row(i).tail(9).transpose();
    gp.Predict(x, &mean, &var, &ws, false);
    gp.Predict(x, &mean, &var_noise, &ws, true);
    for (int o = 0; o < 9; ++o) {
      const double noise_sd = std::sqrt(std::max(0.0, var_noise[o] - var[o]));
      EXPECT_LE(std::abs(mean[o] - y[o]), 3.0 * noise_sd + 1e-9)
          << "sample " << i << " output " << o << ": mean " << mean[o] << ", y " << y[o];
      max_residual = std::max(max_residual, std::abs(mean[o] - y[o]));
      max_target = std::max(max_target, std::abs(y[o]));
    }
  }
  std::cout << "GP at its samples: max |mean - y| " << max_residual << " N, max |y| " << max_target
            << " N\n";
  EXPECT_LT(max_residual, 0.5 * max_target);

  // --num_inducing: the same log into a sparse GP (2 inducing inputs for 3 samples), which
  // gp.yaml says and which appends the same samples (catches the flag ignored).
  const CommandResult sparse = Learn("--model=" + Path("twin/model.yaml") + " --log=" + log +
                                     " --gamma0=1 --eps=1e-3 --filter=0.5 --dwell=1 --gp_input=u"
                                     " --num_inducing=2 --out=" + Path("psi_sparse"));
  ASSERT_EQ(sparse.exit_code, 0) << sparse.err;
  const learning::MultiOutputGp gs = learning::LoadGp(Path("psi_sparse/gp.yaml"), 12, 9);
  EXPECT_TRUE(gs.is_sparse());
  EXPECT_EQ(gs.sparse_output(0).num_inducing(), 2);
  EXPECT_EQ(ReadJson(Path("psi_sparse/summary.json"))["samples"], n);
}

TEST_F(LearnPsiCliTest, BadInputExits2NamingTheFileOrFlag) {
  // A log without q5 (the model has 6 coordinates).
  WriteLog("log.csv", 50, 0.1, [](int, Eigen::Ref<Eigen::RowVectorXd> qu) { qu.setZero(); });
  {
    CsvTable full = ReadCsv(Path("log.csv"));
    std::vector<std::string> cols = full.columns;
    cols.erase(cols.begin() + 6);  // q5
    Eigen::MatrixXd d(full.rows(), 12);
    d << full.data.leftCols(6), full.data.rightCols(6);
    WriteCsv(Path("no_q5.csv"), cols, d);
  }
  CommandResult r = Learn("--model=" + sim_model_ + " --log=" + Path("no_q5.csv") + " --out=" + Path("o1"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(Path("no_q5.csv")), std::string::npos) << r.err;  // names the file
  EXPECT_NE(r.err.find("q0.."), std::string::npos) << r.err;             // and the columns
  r = Learn("--model=" + Path("missing.yaml") + " --log=" + Path("log.csv") + " --out=" + Path("o2"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(Path("missing.yaml")), std::string::npos) << r.err;
  r = Learn("--model=" + sim_model_ + " --log=" + Path("log.csv") + " --kernel=rbf --out=" + Path("o3"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--kernel"), std::string::npos) << r.err;
  r = Learn("--model=" + sim_model_ + " --log=" + Path("log.csv") + " --gamma0=0 --out=" + Path("o4"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--gamma0"), std::string::npos) << r.err;
}

// Steady states whose targets are ~1e160 N (u = 1e160 N m held at three postures; --eps
// so large that every settled hold qualifies): the GP's log marginal likelihood overflows
// at every start, so no output has a usable start. softdob_learn_psi used to exit 0 here
// (Refit returned true and the tool ignored fit_success = false).
TEST_F(LearnPsiCliTest, FailedHyperparameterFitExits3) {
  WriteLog("huge.csv", 301, 0.1, [](int k, Eigen::Ref<Eigen::RowVectorXd> qu) {
    const int hold = k / 100;  // 10 s holds
    for (int a = 0; a < 6; ++a) {
      qu[a] = 1e-3 * (a + 1) * (hold + 1);
      qu[6 + a] = 1e160 * (hold + 1) * (a % 2 ? -1 : 1);
    }
  });
  const CommandResult r = Learn("--model=" + sim_model_ + " --log=" + Path("huge.csv") +
                                " --gamma0=5 --eps=1e300 --dwell=1 --out=" + Path("psi"));
  // Catches the exit code ignoring the fit (0) or confusing it with "no steady state" (4).
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("fit failed"), std::string::npos) << r.err;
  // It is the fit that failed, with enough steady states (catches this test passing for
  // the wrong reason), and the outputs say so.
  const nlohmann::json j = ReadJson(Path("psi/summary.json"));
  EXPECT_GE(j["samples"].get<int>(), 2);
  EXPECT_EQ(j["fit_success"], false);
  EXPECT_TRUE(std::filesystem::exists(Path("psi/gp.yaml")));
}

TEST_F(LearnPsiCliTest, FewerThanTwoSteadyStatesExits4) {
  // u ramps at every sample: no constant-input hold, no steady state.
  WriteLog("ramp.csv", 100, 0.1, [](int k, Eigen::Ref<Eigen::RowVectorXd> qu) {
    qu.setZero();
    qu[6] = 0.01 * k;
  });
  // --eps given: the default (from the data) needs 5 / gamma0 = 10 s of log, this one has 9.9.
  const CommandResult r = Learn("--model=" + sim_model_ + " --log=" + Path("ramp.csv") +
                                " --u_tol=1 --eps=1e-4 --out=" + Path("psi"));
  EXPECT_EQ(r.exit_code, 4) << r.err;  // catches the old code 3 (now the fit's)
  EXPECT_NE(r.err.find("steady states"), std::string::npos) << r.err;
  // The per-hold diagnostic says why: u moves by 0.99 in all, within --u_tol=1 (the default
  // before issue 22; now 1e-3 of u's range, which splits the ramp at every sample), so the
  // log is one hold, and the ramp keeps ||qhat'|| above --eps.
  EXPECT_NE(r.out.find("hold 0 [0, 9.9] s gave no sample: ||qhat'|| never below eps"), std::string::npos)
      << r.out;
  EXPECT_FALSE(std::filesystem::exists(Path("psi/gp.yaml")));  // nothing written
  // With the data's tolerance the ramp is 100 one-sample stretches: one line counts them
  // (was a line per stretch, 20 of them, then "... and 80 more").
  const CommandResult split = Learn("--model=" + sim_model_ + " --log=" + Path("ramp.csv") +
                                    " --eps=1e-4 --out=" + Path("psi_split"));
  EXPECT_EQ(split.exit_code, 4) << split.err;
  EXPECT_EQ(split.out.find("gave no sample: shorter than the dwell"), std::string::npos) << split.out;
  EXPECT_NE(split.out.find("100 constant-input stretches shorter than the dwell"), std::string::npos) << split.out;
}

// Issue 19's scale-free eps: without --eps the threshold comes from the log (3 x its median
// ||qhat'||, reported with the median in summary.json: catches a fixed default or a record
// of another value than was used), the holds of the twin log are still found, and a log too
// short for the observer's 5 / gamma0 s is refused naming --eps (exit 2, nothing written).
TEST_F(LearnPsiCliTest, EpsFromTheLogByDefault) {
  MakeTwinLog();
  const std::string args = "--model=" + Path("twin/model.yaml") + " --log=" + Path("twin/held_out_log.csv") +
                           " --gamma0=1 --filter=0.5 --dwell=1 --gp_input=u";
  const CommandResult r = Learn(args + " --out=" + Path("psi"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("m/s from the log"), std::string::npos) << r.out;
  const nlohmann::json j = ReadJson(Path("psi/summary.json"));
  ASSERT_TRUE(j["eps_from_data"].is_object()) << j.dump();
  const double median = j["eps_from_data"]["median_m_per_s"].get<double>();
  EXPECT_DOUBLE_EQ(j["eps_m_per_s"].get<double>(), 3.0 * median);
  EXPECT_GT(median, 1e-5);  // the twin's mocap noise through the observer, not 0
  EXPECT_GE(j["samples"].get<int>(), 2);
  const CommandResult g = Learn(args + " --eps=1e-3 --out=" + Path("psi_given"));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_TRUE(ReadJson(Path("psi_given/summary.json"))["eps_from_data"].is_null());
  const CommandResult s = Learn("--model=" + Path("twin/model.yaml") + " --log=" + Path("twin/held_out_log.csv") +
                                " --gamma0=0.01 --out=" + Path("short"));
  EXPECT_EQ(s.exit_code, 2) << s.err;
  EXPECT_NE(s.err.find("eps"), std::string::npos) << s.err;
  EXPECT_FALSE(std::filesystem::exists(Path("short/gp.yaml")));
}

TEST_F(LearnPsiCliTest, HelpListsTheExitCodes) {
  const CommandResult r = Learn("--help");
  const std::string text = r.out + r.err;
  // Catches --help drifting from the codes the tool returns.
  EXPECT_NE(text.find("2 bad input"), std::string::npos) << text.substr(0, 2000);
  EXPECT_NE(text.find("3 the hyperparameter fit failed"), std::string::npos);
  EXPECT_NE(text.find("4 fewer than 2"), std::string::npos);
}

}  // namespace
}  // namespace softdob
