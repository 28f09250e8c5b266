// End-to-end test of softdob_estimate: exit codes and summary.json on a quasi-static log.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "estimation/quasi_static_plant.h"
#include "problems/csv_table.h"
#include "problems/model_io.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

namespace fs = std::filesystem;

int RunTool(const std::string& args) {
  const std::string cmd = std::string(SOFTDOB_ESTIMATE_BIN) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class EstimateCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("softdob_estimate_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const Model model = testing::PaperModel();
    WriteModelFile((dir_ / "model.yaml").string(), model);
    QuasiStaticOptions o;
    o.duration = 6.0;
    const Eigen::VectorXd u = testing::PaperInput(), tau = testing::PaperLoad();
    const QuasiStaticLog log = SimulateQuasiStatic(
        model, Eigen::VectorXd::Zero(6), [u](double) { return u; },
        [tau](double t) { return t >= 2.0 - 1e-12 ? tau : Eigen::VectorXd::Zero(6).eval(); }, o);
    std::vector<std::string> cols = {"t"};
    for (const char* p : {"q", "u", "tau_ext"}) {
      for (int a = 0; a < 6; ++a) cols.push_back(p + std::to_string(a));
    }
    Eigen::MatrixXd data(log.t.size(), cols.size());
    data << log.t, log.q, log.u, log.tau_ext;
    WriteCsv((dir_ / "log.csv").string(), cols, data);
    // The same log without one q column.
    cols.erase(cols.begin() + 6);
    Eigen::MatrixXd bad(data.rows(), data.cols() - 1);
    bad << data.leftCols(6), data.rightCols(data.cols() - 7);
    WriteCsv((dir_ / "bad_log.csv").string(), cols, bad);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Args(const std::string& log, const std::string& extra) const {
    return "--model=" + (dir_ / "model.yaml").string() + " --log=" + (dir_ / log).string() +
           " --plots=false " + extra;
  }
  fs::path dir_;
};

TEST_F(EstimateCliTest, WritesEstimateAndSummary) {
  for (const std::string obs : {"constant", "variable"}) {
    const fs::path out = dir_ / ("out_" + obs);
    ASSERT_EQ(RunTool(Args("log.csv", "--observer=" + obs + " --point=3:1 --out=" + out.string())), 0);
    const CsvTable est = ReadCsv((out / "estimate.csv").string());
    EXPECT_EQ(est.CountColumns("tau_hat"), 6);
    EXPECT_EQ(est.CountColumns("f_hat"), 3);
    std::ifstream in(out / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["rows"], 601);
    EXPECT_NEAR(j["contact_time_s"].get<double>(), 2.0, 1e-9);
    // Model (2), 4 s after the step: the e^{-gamma t} term is gone (gamma t >= 20) but the
    // plant still moves (time constant ~1 s), leaving the O(dt^2) hold error bounded in
    // observer_test.cc (< 2e-3 N of 0.25 N); measured 9e-6 (11) and 4e-5 (12) relative.
    EXPECT_LT(j["steady_state_error_relative"].get<double>(), 1e-3);
    EXPECT_LT(j["peak_error_before_contact_N"].get<double>(), 1e-3);
  }
}

// Detection (issue 8): a contact-free calibration log and a log with a load step at 2 s,
// both with 0.1 mm measurement noise on q (a noise-free log gives a zero covariance, which
// is rejected). The covariance is calibrated on the first only; on the second the tool
// writes the covariance columns, events.csv with one event after the step (0.25 N per
// coordinate is ~100 sigma, detected within ~0.3 s) and its localisation, covariance.json.
TEST_F(EstimateCliTest, DetectsContactWithCalibratedCovariance) {
  const Model model = testing::PaperModel();
  const Eigen::VectorXd u = testing::PaperInput(), tau = testing::PaperLoad();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  auto write_noisy = [&](const std::string& name, double duration, bool load) {
    QuasiStaticOptions o;
    o.duration = duration;
    const QuasiStaticLog log = SimulateQuasiStatic(
        model, Eigen::VectorXd::Zero(6), [u](double) { return u; },
        [tau, load](double t) {
          return load && t >= 2.0 - 1e-12 ? tau : Eigen::VectorXd::Zero(6).eval();
        },
        o);
    std::vector<std::string> cols = {"t"};
    for (const char* p : {"q", "u"}) {
      for (int a = 0; a < 6; ++a) cols.push_back(p + std::to_string(a));
    }
    Eigen::MatrixXd data(log.t.size(), cols.size());
    Eigen::MatrixXd q = log.q;
    for (Eigen::Index i = 0; i < q.size(); ++i) q(i) += 1e-4 * n01(rng);
    data << log.t, q, log.u;
    WriteCsv((dir_ / name).string(), cols, data);
  };
  write_noisy("calib.csv", 10.0, false);
  write_noisy("contact.csv", 5.0, true);
  const fs::path out = dir_ / "out_detect";
  ASSERT_EQ(RunTool(Args("contact.csv", "--observer=constant --calibration_log=" +
                                            (dir_ / "calib.csv").string() + " --out=" +
                                            out.string())),
            0);
  const CsvTable est = ReadCsv((out / "estimate.csv").string());
  EXPECT_EQ(est.CountColumns("tau_hat_var"), 6);
  for (const char* c : {"tip3_f_cov_xx", "tip3_f_cov_yz", "statistic", "in_contact"}) {
    EXPECT_EQ(est.Column(c).size(), est.rows()) << c;
  }
  // Variances are positive.
  EXPECT_GT(est.Column("tau_hat_var0").minCoeff(), 0.0);
  const CsvTable ev = ReadCsv((out / "events.csv").string());
  ASSERT_EQ(ev.rows(), 1);
  EXPECT_GT(ev.Column("t_start")[0], 2.0);
  EXPECT_LT(ev.Column("t_detect")[0], 2.5);
  EXPECT_GE(ev.Column("segment")[0], 1);
  EXPECT_TRUE(fs::exists(out / "covariance.json"));
  // The covariance file written by the first run reproduces the same events.
  const fs::path out2 = dir_ / "out_detect2";
  ASSERT_EQ(RunTool(Args("contact.csv", "--observer=constant --covariance=" +
                                            (out / "covariance.json").string() + " --out=" +
                                            out2.string())),
            0);
  EXPECT_EQ(ReadCsv((out2 / "events.csv").string()).rows(), 1);
  // Bad detection input: exit 2.
  const std::string o = " --out=" + (dir_ / "o").string();
  EXPECT_EQ(RunTool(Args("contact.csv", "--covariance=" + (dir_ / "missing.json").string() + o)), 2);
  EXPECT_EQ(RunTool(Args("contact.csv", "--covariance=" + (dir_ / "log.csv").string() + o)), 2);
  EXPECT_EQ(RunTool(Args("contact.csv", "--calibration_log=" + (dir_ / "bad_log.csv").string() + o)), 2);
  EXPECT_EQ(RunTool(Args("contact.csv", "--calibration_log=" + (dir_ / "calib.csv").string() +
                                            " --false_alarm_rate=0.7" + o)),
            2);
  EXPECT_EQ(RunTool(Args("contact.csv", "--calibration_log=" + (dir_ / "calib.csv").string() +
                                            " --covariance=" + (out / "covariance.json").string() + o)),
            2);
}

TEST_F(EstimateCliTest, BadInputExitsWithTwo) {
  const std::string out = "--out=" + (dir_ / "o").string();
  EXPECT_EQ(RunTool(Args("log.csv", "--observer=kalman " + out)), 2);
  EXPECT_EQ(RunTool(Args("log.csv", "--point=4:0.5 " + out)), 2);
  EXPECT_EQ(RunTool(Args("log.csv", "--point=2 " + out)), 2);
  EXPECT_EQ(RunTool(Args("log.csv", "--gamma0=-1 " + out)), 2);
  EXPECT_EQ(RunTool(Args("bad_log.csv", out)), 2);
  EXPECT_EQ(RunTool(Args("missing.csv", out)), 2);
  EXPECT_EQ(RunTool(Args("log.csv", "--out=/proc/softdob_not_writable")), 2);
}

}  // namespace
}  // namespace softdob
