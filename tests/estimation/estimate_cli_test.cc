// End-to-end test of softdob_estimate: exit codes and summary.json on a quasi-static log.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "estimation/cartesian_force.h"
#include "estimation/contact_detector.h"
#include "estimation/estimate_covariance.h"
#include "estimation/quasi_static_plant.h"
#include "problems/csv_table.h"
#include "problems/kinematics.h"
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

// Detection (issue 8): a contact-free calibration log and a log with a contact from 2 s,
// both with 0.1 mm measurement noise on q (a noise-free log gives a zero covariance, which
// is rejected), both starting at rest under u (so the contact log moves only under the
// contact). The contact is a KNOWN point force f = (0.3, -0.2, 0) N held at the middle of
// segment 2: tau_ext(t) = Jc(q(t))^T f. The covariance is calibrated on the first log
// only; on the second the tool writes the covariance columns, events.csv with one event
// after the contact (~0.36 N on the coordinates of segments 1-2 is ~100 sigma, detected
// within ~0.3 s), localised on segment 2 (segment 3 fits as well with 2 more free
// coordinates, whose tau is zero: the likelihood-ratio test prefers 2; segment 1 cannot
// explain segment 2's coordinates), and covariance.json.
// The quasi-static arm (eq. 2) at rest under u (*q_rest), then from t_contact a point force
// f at (segment, s): tau_ext(t) = Jc(q(t))^T f, q(t) from the previous pass (linear between
// samples): the contact moves q by ~K^-1 tau and Jc by ~7 %, so the passes converge by a
// factor ~0.07 each (4 passes: ~2e-5 of tau). 5 s at the default sample period.
QuasiStaticLog KnownContactLog(const Model& model, const Eigen::VectorXd& u,
                               const Eigen::Vector3d& f, int contact_segment, double contact_s,
                               double t_contact, Eigen::VectorXd* q_rest_out) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nq());
  auto input = [u](double) { return u; };
  QuasiStaticOptions rest_options;
  rest_options.duration = 30.0;  // 30 time constants of the slowest mode (K / D = 1 1/s)
  rest_options.sample_period = 1.0;
  rest_options.step = 0.01;
  const Eigen::VectorXd q_rest =
      SimulateQuasiStatic(model, zero, input, {}, rest_options).q.bottomRows(1).transpose();
  auto contact_tau = [&](const Eigen::VectorXd& q) {
    Kinematics kin;
    CalcKinematics(model, q, &kin);
    Eigen::Matrix3Xd jv;
    CalcBodyPoint(model, q, kin, contact_segment, contact_s, &jv);
    return Eigen::VectorXd(jv.transpose() * f);
  };
  QuasiStaticOptions contact_options;
  contact_options.duration = 5.0;
  const double h = contact_options.sample_period;
  Eigen::MatrixXd tau_path = Eigen::MatrixXd::Zero(std::lround(5.0 / h) + 1, 6);
  QuasiStaticLog contact_log;
  for (int pass = 0; pass < 4; ++pass) {
    auto load = [&tau_path, h, t_contact](double t) -> Eigen::VectorXd {
      if (t < t_contact - 1e-12) return Eigen::VectorXd::Zero(6);
      const Eigen::Index k = std::min<Eigen::Index>(static_cast<Eigen::Index>(t / h + 1e-9),
                                                    tau_path.rows() - 2);
      const double a = t / h - k;
      return ((1 - a) * tau_path.row(k) + a * tau_path.row(k + 1)).transpose();
    };
    contact_log = SimulateQuasiStatic(model, q_rest, input, load, contact_options);
    for (Eigen::Index k = 0; k < contact_log.t.size(); ++k) {
      if (contact_log.t[k] >= t_contact - 1e-12) {
        tau_path.row(k) = contact_tau(contact_log.q.row(k).transpose()).transpose();
      }
    }
  }
  const Eigen::Index last = contact_log.t.size() - 1;
  EXPECT_LT((contact_log.tau_ext.row(last) - tau_path.row(last)).norm(), 1e-4 * f.norm());
  EXPECT_EQ(tau_path.rightCols(2).norm(), 0.0);  // Jc has no columns beyond the segment
  *q_rest_out = q_rest;
  return contact_log;
}

TEST_F(EstimateCliTest, DetectsContactWithCalibratedCovariance) {
  const Model model = testing::PaperModel();
  const Eigen::VectorXd u = testing::PaperInput();
  const Eigen::Vector3d f(0.3, -0.2, 0.0);
  const int contact_segment = 1;  // 0-based: the events file says 2
  const double contact_s = 0.5, t_contact = 2.0;
  Eigen::VectorXd q_rest;
  const QuasiStaticLog contact_log =
      KnownContactLog(model, u, f, contact_segment, contact_s, t_contact, &q_rest);
  const double h = QuasiStaticOptions().sample_period;
  auto input = [u](double) { return u; };
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  auto write_noisy = [&](const std::string& name, const QuasiStaticLog& log) {
    std::vector<std::string> cols = {"t"};
    for (const char* p : {"q", "u"}) {
      for (int a = 0; a < 6; ++a) cols.push_back(p + std::to_string(a));
    }
    Eigen::MatrixXd data(log.t.size(), cols.size());
    Eigen::MatrixXd q = log.q;
    for (Eigen::Index i = 0; i < q.size(); ++i) q(i) += 1e-4 * n01(rng);
    data << log.t, q, log.u;
    WriteCsv((dir_ / name).string(), cols, data);
    return data;
  };
  QuasiStaticOptions calib_options;
  calib_options.duration = 10.0;
  write_noisy("calib.csv", SimulateQuasiStatic(model, q_rest, input, {}, calib_options));
  const Eigen::MatrixXd contact = write_noisy("contact.csv", contact_log);
  const fs::path out = dir_ / "out_detect";
  // A 10 s hold: a calibration at rest (no motion term).
  ASSERT_EQ(RunTool(Args("contact.csv", "--observer=constant --detector=threshold --calibration_motion=false --calibration_log=" +
                                            (dir_ / "calib.csv").string() + " --out=" +
                                            out.string())),
            0);
  const CsvTable est = ReadCsv((out / "estimate.csv").string());
  ASSERT_EQ(est.rows(), contact.rows());
  const CsvTable ev = ReadCsv((out / "events.csv").string());
  ASSERT_EQ(ev.rows(), 1);
  const double t_detect = ev.Column("t_detect")[0];
  EXPECT_GT(ev.Column("t_start")[0], 2.0);
  EXPECT_LT(t_detect, 2.5);
  // Localised where the force was applied, with that force, up to its component along the
  // direction v3 that Jc (3 x 4 at the peak) hardly sees: the arm hangs nearly straight, so
  // a force along ~z barely loads the coordinates (singular values 1.0, 1.0, 0.012) and
  // that component is noise (0.1 N here). The rest is the noise of the peak sample, biased
  // outwards by picking the largest statistic: measured 2.8 % of |f|.
  EXPECT_EQ(ev.Column("segment")[0], contact_segment + 1);
  EXPECT_NEAR(ev.Column("s")[0], contact_s, 0.05);
  {
    const Eigen::Index peak = std::lround(ev.Column("t_peak")[0] / h);
    ASSERT_GE(contact_log.t[peak], t_contact);
    const Eigen::VectorXd q_peak = contact_log.q.row(peak).transpose();
    Kinematics kin;
    CalcKinematics(model, q_peak, &kin);
    Eigen::Matrix3Xd jv;
    CalcBodyPoint(model, q_peak, kin, contact_segment, contact_s, &jv);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jv, Eigen::ComputeFullU);
    ASSERT_LT(svd.singularValues()[2], 0.05 * svd.singularValues()[1]);
    const Eigen::Vector3d v3 = svd.matrixU().col(2);
    const Eigen::Vector3d f_hat(ev.Column("f0")[0], ev.Column("f1")[0], ev.Column("f2")[0]);
    const Eigen::Vector3d e = f_hat - f;
    EXPECT_LT((e - v3 * v3.dot(e)).norm(), 0.1 * f.norm()) << "f_hat " << f_hat.transpose();
  }
  // The covariance columns are those of the calibrated model in covariance.json: at the
  // constant gain gamma = 10 1/s, Sigma = gamma W / 2 + Sigma_model on every row; the
  // statistic is tau_hat^T Sigma^-1 tau_hat, above_on its test against the chi-square(6)
  // 99 % quantile, in_contact true from the detection to the end of the log (the force is
  // held); tip3_f_cov is P Sigma P^T at the tip of segment 3 and the measured q.
  ASSERT_TRUE(fs::exists(out / "covariance.json"));
  std::ifstream cov_in(out / "covariance.json");
  const nlohmann::json cj = nlohmann::json::parse(cov_in);
  auto matrix = [](const nlohmann::json& rows) {
    Eigen::MatrixXd m(rows.size(), rows.size());
    for (size_t r = 0; r < rows.size(); ++r) {
      for (size_t c = 0; c < rows.size(); ++c) m(r, c) = rows[r][c].get<double>();
    }
    return m;
  };
  TauCovarianceModel cm;
  cm.gamma = cj["gamma_per_s"].get<double>();
  cm.noise_intensity = matrix(cj["noise_intensity_N2s"]);
  cm.model_error = matrix(cj["model_error_N2"]);
  EXPECT_EQ(cm.gamma, 10.0);
  Eigen::MatrixXd sigma;
  CalcTauCovariance(cm, 10.0, Eigen::VectorXd(), &sigma);
  ASSERT_GT(sigma.diagonal().minCoeff(), 0.0);
  const double on = ChiSquareQuantile(0.99, 6);
  CartesianForceMapper mapper(model);
  Eigen::MatrixXd tau_hat(est.rows(), 6), var(est.rows(), 6);
  for (int a = 0; a < 6; ++a) {
    tau_hat.col(a) = est.Column("tau_hat" + std::to_string(a));
    var.col(a) = est.Column("tau_hat_var" + std::to_string(a));
  }
  const Eigen::VectorXd t = est.Column("t"), statistic = est.Column("statistic"),
                        above_on = est.Column("above_on"), in_contact = est.Column("in_contact");
  for (Eigen::Index k = 0; k < est.rows(); ++k) {
    ASSERT_TRUE(testing::MatricesNear(Eigen::VectorXd(var.row(k).transpose()),
                                      Eigen::VectorXd(sigma.diagonal()),
                                      1e-12 * sigma.diagonal().maxCoeff()))
        << "row " << k;
    const double d2 = CalcNees(tau_hat.row(k).transpose(), sigma);
    ASSERT_NEAR(statistic[k], d2, 1e-9 * (1 + d2)) << "row " << k;
    ASSERT_EQ(above_on[k], d2 > on ? 1 : 0) << "row " << k;
    ASSERT_EQ(in_contact[k], t[k] >= t_detect - 1e-9 ? 1 : 0) << "row " << k;
  }
  for (Eigen::Index k : {Eigen::Index(100), Eigen::Index(est.rows() - 1)}) {
    const Eigen::VectorXd q = contact.row(k).segment(1, 6).transpose();
    const Eigen::Matrix3d want = CalcForceCovariance(&mapper, q, 2, 1.0, sigma);
    EXPECT_NEAR(est.Column("tip3_f_cov_xx")[k], want(0, 0), 1e-9 * want.norm()) << k;
    EXPECT_NEAR(est.Column("tip3_f_cov_yz")[k], want(1, 2), 1e-9 * want.norm()) << k;
  }
  // The covariance file written by the first run reproduces the same events.
  const fs::path out2 = dir_ / "out_detect2";
  ASSERT_EQ(RunTool(Args("contact.csv", "--observer=constant --detector=threshold --covariance=" +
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
                                            " --calibration_motion=false --false_alarm_rate=0.7" + o)),
            2);
  EXPECT_EQ(RunTool(Args("contact.csv", "--calibration_log=" + (dir_ / "calib.csv").string() +
                                            " --calibration_motion=false --covariance=" +
                                            (out / "covariance.json").string() + o)),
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
