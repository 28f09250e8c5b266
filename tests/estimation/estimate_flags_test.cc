// Behaviour tests of softdob_estimate's flags, run through the binary: --observer=learned
// (with a GP from softdob_learn_psi), --gains with --gp, --hold=zoh/foh, --pinv=damped/
// truncated, --localise=false. Each assertion says what wrong code it catches.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "estimation/cartesian_force.h"
#include "estimation/learned_observer.h"
#include "estimation/quasi_static_plant.h"
#include "learning/gp_io.h"
#include "problems/csv_table.h"
#include "problems/kinematics.h"
#include "problems/model_io.h"
#include "tests/estimation/cli_test_util.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunCommand;
using testing::SourcePath;

const std::string kGolden = SourcePath("tests/data/estimate_golden");

class EstimateFlagsTest : public testing::CliTest {
 protected:
  // Runs softdob_estimate into OUT = dir_/name; returns its estimate.csv.
  CsvTable Estimate(const std::string& name, const std::string& args) {
    const CommandResult r = RunCommand(std::string(SOFTDOB_ESTIMATE_BIN) + " --plots=false --out=" +
                                           Path(name) + " " + args,
                                       dir_);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return ReadCsv(Path(name + "/estimate.csv"));
  }
  // A quasi-static log of the paper's 6-DOF model (eq. 2, exact plant of Theorem 1).
  void WriteQuasiStaticLog(const std::string& name, const QuasiStaticLog& log) {
    std::vector<std::string> cols = {"t"};
    for (const char* p : {"q", "u", "tau_ext"}) {
      for (int a = 0; a < 6; ++a) cols.push_back(p + std::to_string(a));
    }
    Eigen::MatrixXd data(log.t.size(), cols.size());
    data << log.t, log.q, log.u, log.tau_ext;
    WriteCsv(Path(name), cols, data);
  }
};

// The hold index of every row: a new hold where some u changes by more than 1 unit.
std::vector<int> HoldIndex(const Eigen::MatrixXd& u) {
  std::vector<int> hold(u.rows(), 0);
  for (Eigen::Index k = 1; k < u.rows(); ++k) {
    const bool changed = (u.row(k) - u.row(k - 1)).lpNorm<Eigen::Infinity>() > 1.0;
    hold[k] = hold[k - 1] + (changed ? 1 : 0);
  }
  return hold;
}

// Contact-free error of an estimate: per hold, ||mean tau_hat|| over the hold's last 40 %
// (settled, the sample noise averaged out), averaged over holds. On a contact-free log
// tau_ext = 0, so this is the observer's bias: the model error it does not explain.
double MeanHoldBias(const CsvTable& est, const Eigen::MatrixXd& u) {
  const std::vector<int> hold = HoldIndex(u);
  const Eigen::VectorXd t = est.Column("t");
  const Eigen::MatrixXd tau = est.Columns("tau_hat");
  double sum = 0.0;
  int holds = 0;
  for (size_t k0 = 0; k0 < hold.size();) {
    size_t k1 = k0;
    while (k1 < hold.size() && hold[k1] == hold[k0]) ++k1;
    const double t_from = t[k0] + 0.6 * (t[k1 - 1] - t[k0]);
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(tau.cols());
    int n = 0;
    for (size_t k = k0; k < k1; ++k) {
      if (t[k] >= t_from) {
        mean += tau.row(k).transpose();
        ++n;
      }
    }
    if (n > 10) {
      sum += (mean / n).norm();
      ++holds;
    }
    k0 = k1;
  }
  return holds ? sum / holds : NAN;
}

// --observer=learned with a GP that softdob_learn_psi trained on a short twin log (5
// contact-free random-pressure holds of 6 s, motion-capture noise): on that same log the
// learned observer's bias is well below the constant observer's (same gamma0).
TEST_F(EstimateFlagsTest, LearnedObserverBeatsConstantOnItsTrainingLog) {
  const CommandResult twin = RunCommand(
      std::string(SOFTDOB_TWIN_BIN) + " --experiments=held_out --held_out_holds=5 "
                                      "--hold_time=6 --threads=1 --out=" + Path("twin"),
      dir_);
  ASSERT_EQ(twin.exit_code, 0) << twin.err;
  const std::string model = Path("twin/model.yaml"), log = Path("twin/held_out_log.csv");
  // gamma0 = 1: 5 / gamma = 5 s settles within a hold; eps 1e-3 m/s picks settled samples.
  const CommandResult learn = RunCommand(
      std::string(SOFTDOB_LEARN_PSI_BIN) + " --model=" + model + " --log=" + log +
          " --gamma0=1 --eps=1e-3 --filter=0.5 --dwell=1 --gp_input=u --out=" + Path("psi"),
      dir_);
  ASSERT_EQ(learn.exit_code, 0) << learn.err;
  const std::string common = "--model=" + model + " --log=" + log + " --gamma0=1";
  const CsvTable constant = Estimate("constant", common + " --observer=constant");
  const CsvTable learned =
      Estimate("learned", common + " --observer=learned --gp=" + Path("psi/gp.yaml") + " --gp_input=u");
  const Eigen::MatrixXd u = ReadCsv(log).Columns("u");
  const double bias_constant = MeanHoldBias(constant, u), bias_learned = MeanHoldBias(learned, u);
  std::cout << "contact-free bias: constant " << bias_constant << " N, learned " << bias_learned
            << " N\n";
  // The twin's truth differs from the nominal model (measured: ~1.0 N per hold). Catches a
  // twin/log that lost its reality gap, which would make the comparison below vacuous.
  EXPECT_GT(bias_constant, 0.5);
  // Measured 0.23 vs 0.99 N (ratio 0.23): what is left is the noise of the single-sample
  // GP targets (gamma0 D sigma_q, ~0.2-0.3 N), not model error. The margin 0.5 catches a
  // GP correction that is not applied (ratio 1), applied with the wrong sign (ratio ~2),
  // or fed the wrong input (--gp_input ignored: q instead of u gives another Psi_hat).
  EXPECT_LT(bias_learned, 0.5 * bias_constant);
}

// gp.yaml's input record (issue 19): softdob_estimate takes --gp_input / --gp_u_scale from
// it, and refuses a given one that differs, naming the file and the field, exit 2, nothing
// written. The golden GP (input u, scale 1e-5, saved before records existed) gets a record.
TEST_F(EstimateFlagsTest, AGpFedAnotherInputThanItsRecordIsRefused) {
  const learning::MultiOutputGp gp = learning::LoadGp(kGolden + "/gp.yaml", 12, 9);
  GpInputOptions u_in;
  u_in.input = GpInput::kU;
  u_in.u_scale = 1e-5;
  learning::SaveGp(gp, Path("gp_u.yaml"), MakeGpInputRecord(u_in, 9, 12));
  const std::string common = "--plots=false --model=" + kGolden + "/model.yaml --log=" + kGolden +
                             "/table.csv --gamma0=0.5 --observer=learned --gp=" + Path("gp_u.yaml");
  auto run = [&](const std::string& name, const std::string& extra) {
    return RunCommand(std::string(SOFTDOB_ESTIMATE_BIN) + " " + common + " --out=" + Path(name) + " " + extra, dir_);
  };
  // Without --gp_input the file's (u) is used: the same estimate as --gp_input=u given.
  const CommandResult plain = run("from_record", "");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const CommandResult same = run("given_u", "--gp_input=u --gp_u_scale=1e-5");
  ASSERT_EQ(same.exit_code, 0) << same.err;
  EXPECT_EQ(ReadCsv(Path("from_record/estimate.csv")).data, ReadCsv(Path("given_u/estimate.csv")).data);
  // A different kind, and a different scale: exit 2 naming the file and field, no output.
  const CommandResult q = run("given_q", "--gp_input=q");
  EXPECT_EQ(q.exit_code, 2) << q.err;
  EXPECT_NE(q.err.find("gp_u.yaml"), std::string::npos) << q.err;
  EXPECT_NE(q.err.find("input.kind"), std::string::npos) << q.err;
  EXPECT_FALSE(fs::exists(Path("given_q/estimate.csv")));
  const CommandResult scale = run("given_scale", "--gp_input=u --gp_u_scale=1");
  EXPECT_EQ(scale.exit_code, 2) << scale.err;
  EXPECT_NE(scale.err.find("input.scale"), std::string::npos) << scale.err;
  EXPECT_FALSE(fs::exists(Path("given_scale/estimate.csv")));
}

// --gains with --gp: the tuned schedule plus the GP correction of eq. (14). The schedule's
// gain does not depend on tau_hat, so the two runs share gamma(t) and their difference
// obeys a linear filter of Psi_hat: in a settled constant-u hold, tau_hat(--gains) -
// tau_hat(--gains --gp) = Psi_hat(q, u), the GP's mean (Psi_hat enters r, and tau_hat
// converges to -(r + Psi_hat)).
TEST_F(EstimateFlagsTest, GainsWithGpShiftsTauHatByTheGpMean) {
  const std::string common = "--model=" + kGolden + "/model.yaml --log=" + kGolden +
                             "/cal.csv --gains=" + kGolden + "/gains.yaml";
  const CsvTable plain = Estimate("gains", common);
  // Ungated (--gp_gate=false): cal.csv's holds are not the GP's training states, where the
  // gate would switch Psi_hat off; this test is about --gains and --gp together.
  const CsvTable with_gp =
      Estimate("gains_gp", common + " --gp=" + kGolden + "/gp.yaml --gp_input=u --gp_gate=false");
  const CsvTable log = ReadCsv(kGolden + "/cal.csv");
  const Eigen::MatrixXd q = log.Columns("q"), u = log.Columns("u");
  auto gp = std::make_shared<learning::MultiOutputGp>(learning::LoadGp(kGolden + "/gp.yaml", 12, 9));
  GpInputOptions inputs;
  inputs.input = GpInput::kU;
  inputs.gate = false;
  GpCorrection corr(gp, 9, 12, inputs);
  // The last sample of each hold longer than 10 s (cal.csv: two 24 s holds at 10 Hz; the
  // 0.5 s ramp between them changes u at every sample).
  const Eigen::VectorXd t = log.Column("t");
  const std::vector<int> hold = HoldIndex(u);
  std::vector<int> ends;
  for (size_t k0 = 0; k0 < hold.size();) {
    size_t k1 = k0;
    while (k1 < hold.size() && hold[k1] == hold[k0]) ++k1;
    if (t[k1 - 1] - t[k0] > 10.0) ends.push_back(static_cast<int>(k1) - 1);
    k0 = k1;
  }
  int checked = 0;
  for (int k : ends) {
    Eigen::VectorXd psi;
    corr.Calc(q.row(k).transpose(), u.row(k).transpose(), &psi);
    const Eigen::VectorXd diff = (plain.Columns("tau_hat").row(k) - with_gp.Columns("tau_hat").row(k)).transpose();
    std::cout << "t = " << t[k] << ": |Psi_hat| " << psi.norm() << " N, |diff - Psi_hat| "
              << (diff - psi).norm() << " N\n";
    // Catches a GP that does nothing here (diff = 0 with a |Psi_hat| of 0.4 N).
    EXPECT_GT(psi.norm(), 0.1);
    // Measured |diff - Psi_hat| / |Psi_hat| 4e-4 and 1.2e-3 (gamma varies with the noisy q, so the
    // linear filter's gain is not exactly 1). 2 % catches --gp ignored with --gains (diff 0),
    // the correction's sign flipped (diff = -Psi_hat), a wrong GP input (q or [q; u] instead
    // of u) or a scale other than 1 on Psi_hat.
    EXPECT_LT((diff - psi).norm(), 0.02 * psi.norm()) << "diff " << diff.transpose() << "\npsi "
                                                       << psi.transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 2);  // both holds of cal.csv (catches a log that lost a hold)
}

// --hold: a constant external torque on the quasi-static plant (eq. 2, the exact plant of
// Theorem 1) driven by a ramp in u, sampled coarsely (0.2 s). The paper's arm (chambers:
// A constant) without gravity makes eq. (2) linear, so once the plant's transient has
// decayed (K / D >= 5 /s) q is linear in t as well: foh (inputs linear between samples)
// is then the exact input and recovers tau_ext to rounding; zoh (u held at the new sample)
// sees A u too large by the ramp's A du / 2 over each step.
TEST_F(EstimateFlagsTest, FohRecoversConstantTorqueUnderRampInputBetterThanZoh) {
  Model model = ReadModelFile(SourcePath("data/models/paper_arm.yaml"));
  model.gravity.setZero();
  WriteModelFile(Path("model.yaml"), model);
  ASSERT_EQ(model.nq(), 9);
  ASSERT_EQ(model.nu(), 12);
  QuasiStaticOptions o;
  o.duration = 10.0;
  o.sample_period = 0.2;
  Eigen::VectorXd u0 = Eigen::VectorXd::Zero(12);
  u0(0) = 2e4;  // Pa; chamber 1 of segment 1, chambers 2 and 3 of segments 2 and 3
  u0(5) = 1e4;
  u0(10) = 1.5e4;
  Eigen::VectorXd tau(9);
  tau << 0.3, -0.2, 0.1, -0.1, 0.25, 0.05, 0.2, 0.1, -0.15;  // N
  const QuasiStaticLog log = SimulateQuasiStatic(
      model, Eigen::VectorXd::Zero(9), [u0](double t) { return (u0 * (1.0 + 0.3 * t)).eval(); },
      [tau](double) { return tau; }, o);
  std::vector<std::string> cols = {"t"};
  for (int a = 0; a < 9; ++a) cols.push_back("q" + std::to_string(a));
  for (int a = 0; a < 12; ++a) cols.push_back("u" + std::to_string(a));
  Eigen::MatrixXd data(log.t.size(), cols.size());
  data << log.t, log.q, log.u;
  WriteCsv(Path("ramp.csv"), cols, data);
  const std::string common = "--model=" + Path("model.yaml") + " --log=" + Path("ramp.csv") +
                             " --observer=constant --gamma0=5";
  const CsvTable foh = Estimate("foh", common + " --hold=foh");
  const CsvTable zoh = Estimate("zoh", common + " --hold=zoh");
  const int last = foh.rows() - 1;
  const double err_foh = (foh.Columns("tau_hat").row(last).transpose() - tau).norm();
  const double err_zoh = (zoh.Columns("tau_hat").row(last).transpose() - tau).norm();
  std::cout << "final |tau_hat - tau_ext| (|tau_ext| " << tau.norm() << " N): foh " << err_foh
            << " N, zoh " << err_zoh << " N\n";
  // Catches --hold ignored (the two runs identical).
  EXPECT_GT((foh.Columns("tau_hat") - zoh.Columns("tau_hat")).cwiseAbs().maxCoeff(), 1e-3);
  // After 10 s the plant's and the observer's transients are below e^-50: measured foh
  // error 1.6e-12 N (|tau_ext| 0.54 N). 1e-9 N catches foh treating u as held, a mis-timed ramp (u
  // interpolated towards the wrong sample) or an observer step that is not exact for
  // linear inputs.
  EXPECT_LT(err_foh, 1e-9);
  // zoh's bias: measured 0.051 N. Catches zoh doing foh's interpolation (then exact).
  EXPECT_GT(err_zoh, 1e-2);
}

// --pinv: near a singular tip Jacobian (an almost straight posture: the tip's motion along
// the backbone is second order in q), truncated (with a cut-off that keeps the small
// singular value) and damped (lambda) pseudo-inverses of Jc^T. Checked against their closed
// forms, computed here without the mapper's SVD: truncated with every direction kept is the
// least-squares f = (Jc Jc^T)^-1 Jc tau, damped is f = (Jc Jc^T + lambda^2 I)^-1 Jc tau.
TEST_F(EstimateFlagsTest, DampedPinvGivesSmallerForceNearSingularJacobian) {
  const Model model = testing::PaperModel();
  WriteModelFile(Path("model.yaml"), model);
  Eigen::VectorXd q(6);
  q << 1e-3, -5e-4, 2e-3, 1e-3, -1e-3, 5e-4;
  // A constant posture held for 3 s with u = 0: tau_hat -> K q + G(q) (what holds it there).
  const int n = 301;
  Eigen::MatrixXd data(n, 13);
  for (int k = 0; k < n; ++k) {
    data(k, 0) = 0.01 * k;
    data.row(k).segment(1, 6) = q.transpose();
    data.row(k).tail(6).setZero();
  }
  std::vector<std::string> cols = {"t"};
  for (const char* p : {"q", "u"}) {
    for (int a = 0; a < 6; ++a) cols.push_back(p + std::to_string(a));
  }
  WriteCsv(Path("still.csv"), cols, data);
  Kinematics kin;
  CalcKinematics(model, q, &kin);
  Eigen::Matrix3Xd jc;
  CalcBodyPoint(model, q, kin, 2, 1.0, &jc);
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3Xd>(jc).singularValues();
  std::cout << "tip singular values " << sv.transpose() << "\n";
  // The posture is near-singular (catches a posture that is not: the comparison would be
  // vacuous), and its smallest singular value is above --pinv_tol=1e-6 below.
  ASSERT_LT(sv[2] / sv[0], 0.01);
  ASSERT_GT(sv[2] / sv[0], 1e-5);
  const double lambda = 1e-2;
  const std::string common = "--model=" + Path("model.yaml") + " --log=" + Path("still.csv") +
                             " --observer=constant --gamma0=10 --point=3:1";
  const CsvTable truncated = Estimate("truncated", common + " --pinv=truncated --pinv_tol=1e-6");
  const CsvTable damped = Estimate("damped", common + " --pinv=damped --pinv_damping=1e-2");
  const int last = truncated.rows() - 1;
  const Eigen::VectorXd tau_hat = truncated.Columns("tau_hat").row(last).transpose();
  const Eigen::Vector3d f_trunc = truncated.Columns("f_hat").row(last).transpose();
  const Eigen::Vector3d f_damp = damped.Columns("f_hat").row(last).transpose();
  const Eigen::Matrix3d jjt = jc * jc.transpose();
  const Eigen::Vector3d f_ls = jjt.ldlt().solve(jc * tau_hat);
  const Eigen::Vector3d f_tik =
      (jjt + lambda * lambda * Eigen::Matrix3d::Identity()).ldlt().solve(jc * tau_hat);
  std::cout << "|f_hat|: truncated " << f_trunc.norm() << " N (least squares " << f_ls.norm()
            << "), damped " << f_damp.norm() << " N (Tikhonov " << f_tik.norm() << ")\n";
  // Catches a wrong formula in either map, --pinv_damping or --pinv_tol ignored (the
  // default cut-off 1e-2 would drop the small direction; the default lambda 1e-3 gives
  // another force), or the two methods swapped. The tolerance covers the conditioning
  // (s_max / s_min ~ 400) of the normal equations used here.
  EXPECT_LT((f_trunc - f_ls).norm(), 1e-6 * f_ls.norm());
  EXPECT_LT((f_damp - f_tik).norm(), 1e-6 * f_tik.norm());
  EXPECT_EQ(truncated.Column("f_rank")[last], 3);  // every direction kept (--pinv_tol)
  // The point of damping: measured |f_damped| / |f_truncated| = 0.41 here. Catches --pinv
  // ignored (ratio 1) and damping that does not shrink the small singular direction.
  EXPECT_LT(f_damp.norm(), 0.6 * f_trunc.norm());
}

// --localise=false: events.csv without the localisation columns, the same events.
TEST_F(EstimateFlagsTest, LocaliseFalseDropsLocalisationColumnsKeepsEvents) {
  const std::string common = "--model=" + kGolden + "/model.yaml --log=" + kGolden +
                             "/pole.csv --observer=learned --gamma0=0.5 --gp=" + kGolden +
                             "/gp.yaml --gp_input=u --point=3:1 --calibration_motion=false --calibration_log=" +
                             kGolden + "/cal.csv --detector=threshold";
  Estimate("on", common);
  Estimate("off", common + " --localise=false");
  const CsvTable on = ReadCsv(Path("on/events.csv"), 0), off = ReadCsv(Path("off/events.csv"), 0);
  const std::vector<std::string> base = {"event", "t_start", "t_detect", "t_end", "t_peak",
                                         "peak_statistic", "peak_tau_norm", "max_tau_norm"};
  // Catches localisation columns written without localisation (or base columns lost).
  EXPECT_EQ(off.columns, base);
  // Catches --localise=false silently ignored (the localised run has segment, s, p*, f*).
  for (const char* c : {"segment", "s", "p0", "f0", "chi2", "ambiguous"}) {
    EXPECT_GE(on.ColumnIndex(c), 0) << c;
  }
  // Catches a log/detector change that leaves no events to compare (pole.csv: 2 pushes
  // and the start of a third).
  ASSERT_GE(on.rows(), 2);
  // The same events: localisation only annotates them (catches localisation feeding back
  // into detection, or events dropped when not localised).
  ASSERT_EQ(on.rows(), off.rows());
  for (const std::string& c : base) {
    EXPECT_TRUE(on.Column(c) == off.Column(c)) << c;
  }
}

// P(chi-square(dof) >= x) from its closed forms, not the library's ChiSquareSurvival: for
// even dof = 2m, e^{-x/2} sum_{j<m} (x/2)^j / j!; for odd dof = 2m + 1, erfc(sqrt(x/2)) +
// sqrt(2x/pi) e^{-x/2} sum_{j<m} x^j / (1 3 5 ... (2j+1)).
double ChiSquareSurvivalClosedForm(double x, int dof) {
  double term = 1.0, sum = 0.0;
  if (dof % 2 == 0) {
    for (int j = 0; j < dof / 2; ++j) {
      if (j > 0) term *= x / (2.0 * j);
      sum += term;
    }
    return std::exp(-x / 2) * sum;
  }
  for (int j = 0; j < (dof - 1) / 2; ++j) {
    if (j > 0) term *= x / (2.0 * j + 1);
    sum += term;
  }
  return std::erfc(std::sqrt(x / 2)) + std::sqrt(2 * x / M_PI) * std::exp(-x / 2) * sum;
}

// The localiser's degrees of freedom from the event's segment (1-based) on the golden arm
// (3 segments of 3 coordinates): nq minus the rank of d(Jc^T f)/d(s, f), 4 where the
// contact's segment and those before it have 4 or more coordinates, 3 on the first segment
// (Jc^T has nonzero rows only for its 3 coordinates; localisation.h, LocalisationScore).
int LocaliserDof(int nq, int segment) { return nq - std::min(4, 3 * segment); }

// events.csv's predicted columns (issue 22): the solution scored under the predicted
// covariance (the load's noise + Sigma(t_peak) - gamma W / 2). They follow runner_up_chi2,
// and every column before them keeps its position (readers by position; the contact
// inference's columns come after, located here by name). With --localise_covariance=predicted
// the inference itself weighs the load with that covariance, so chi2_predicted is its chi2
// recomputed (catches Score weighing with another covariance or another residual) and
// ambiguous_predicted is Score's runner-up test on the same candidates; with the default
// (noise) chi2_predicted is below chi2 (the predicted covariance contains the noise).
TEST_F(EstimateFlagsTest, PredictedColumnsAreTheLocalisersChi2UnderPredicted) {
  const std::string common = "--model=" + kGolden + "/model.yaml --log=" + kGolden +
                             "/pole.csv --observer=learned --gamma0=0.5 --gp=" + kGolden +
                             "/gp.yaml --gp_input=u --point=3:1 --calibration_motion=false --calibration_log=" +
                             kGolden + "/cal.csv --detector=threshold";
  Estimate("noise", common);
  Estimate("predicted", common + " --localise_covariance=predicted");
  const CsvTable n = ReadCsv(Path("noise/events.csv")), p = ReadCsv(Path("predicted/events.csv"));
  const std::vector<std::string> by_position = {
      "event", "t_start", "t_detect", "t_end", "t_peak", "peak_statistic", "peak_tau_norm",
      "max_tau_norm", "segment", "s", "p0", "p1", "p2", "f0", "f1", "f2", "f_norm", "chi2",
      "residual", "ambiguous", "runner_up_segment", "runner_up_s", "runner_up_chi2",
      "chi2_predicted", "dof", "p_value", "ambiguous_predicted"};
  for (const CsvTable* t : {&n, &p}) {
    ASSERT_GT(t->columns.size(), by_position.size());
    EXPECT_EQ(std::vector<std::string>(t->columns.begin(), t->columns.begin() + by_position.size()),
              by_position);
  }
  ASSERT_GE(p.rows(), 2);
  // dof from the segment and p_value = P(chi-square(dof) >= chi2_predicted) by the closed
  // form, in both runs. Every event of this log is on segment 1 (dof 9 - 3 = 6), so this
  // catches dof = nq - 4 everywhere (or the inference's nq - 3 on another segment), the CDF
  // for the survival function, the p-value of chi2 rather than chi2_predicted, or of another
  // dof. Tolerance: the CSV's 17 digits agree with the closed form to the last printed digit
  // (measured); 1e-9 relative (+1e-300 for an underflow) is rounding with a margin, while a
  // dof off by one moves these p-values (0.09 ... 0.996) by 2.5e-3 to 57 % relative.
  auto check_p_values = [](const CsvTable& t, const std::string& run) {
    for (int r = 0; r < t.rows(); ++r) {
      SCOPED_TRACE(run + ": event " + std::to_string(r + 1));
      const int dof = LocaliserDof(9, static_cast<int>(t.Column("segment")[r]));
      EXPECT_EQ(t.Column("dof")[r], dof);
      const double want = ChiSquareSurvivalClosedForm(t.Column("chi2_predicted")[r], dof);
      EXPECT_NEAR(t.Column("p_value")[r], want, 1e-9 * want + 1e-300);
    }
  };
  for (int r = 0; r < p.rows(); ++r) {
    SCOPED_TRACE("event " + std::to_string(r + 1));
    // The inference's chi2 is its whitened least-squares residual (a solve with the
    // covariance's Cholesky factor); Score recomputes the residual at the same point and
    // force and whitens it with the factor's explicit inverse. Equal to rounding: measured
    // at most 4e-16 relative on these 3 events; 1e-9 relative is a wide margin, while the
    // noise covariance instead of the predicted one moves chi2 by 27-64 % here (the noise
    // run's chi2 against its chi2_predicted).
    const double chi2 = p.Column("chi2")[r];
    EXPECT_NEAR(p.Column("chi2_predicted")[r], chi2, 1e-9 * chi2);
    // ambiguous_predicted: Score's runner-up (the best other candidate more than
    // min_separation away, re-scored under the same covariance: the runner_up_chi2 column
    // to rounding) within ambiguity_chi2 = 1 of the best.
    const double gap = p.Column("runner_up_chi2")[r] - p.Column("chi2_predicted")[r];
    ASSERT_GT(std::abs(gap - 1.0), 1e-6) << "a gap at the threshold: rounding could decide";
    EXPECT_EQ(p.Column("ambiguous_predicted")[r], gap < 1.0 ? 1 : 0);
  }
  check_p_values(p, "predicted");
  ASSERT_GE(n.rows(), 2);
  for (const CsvTable* t : {&n, &p}) {
    for (int r = 0; r < t->rows(); ++r) {
      // ambiguous is the inference's: some credible-set flag (bits 1, 2, 4) set.
      EXPECT_EQ(t->Column("ambiguous")[r], t->Column("flags")[r] != 0 ? 1 : 0) << "event " << r + 1;
    }
  }
  for (int r = 0; r < n.rows(); ++r) {
    // Without a baseline (has_baseline 0) the noise run's covariance keeps the posture's
    // bias too, so both statistics weigh the same residual with the same covariance (to
    // rounding, 1e-9 relative as above); with one, the predicted covariance is larger.
    if (n.Column("has_baseline")[r] == 0.0) {
      EXPECT_NEAR(n.Column("chi2_predicted")[r], n.Column("chi2")[r], 1e-9 * n.Column("chi2")[r]) << "event " << r + 1;
    } else {
      EXPECT_LT(n.Column("chi2_predicted")[r], n.Column("chi2")[r]) << "event " << r + 1;
    }
  }
  check_p_values(n, "noise");
}

}  // namespace
}  // namespace softdob
