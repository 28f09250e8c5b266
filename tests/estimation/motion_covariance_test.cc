// The covariance's motion term (estimation/estimate_covariance.h, issue 18) and the momentum
// observer inside the Estimator (estimation/estimator.h, ObserverKind::kMomentum), on the
// full dynamics (1) simulated by problems/simulator.h on the paper's robot.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "estimation/estimator.h"
#include "estimation/estimator_io.h"
#include "estimation/momentum_observer.h"
#include "problems/errors.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"

namespace softdob {
namespace {

constexpr double kDt = 0.01;      // [s] 100 Hz, like motion capture
constexpr double kNoise = 1e-4;   // [m] motion-capture noise on q
constexpr double kGamma = 10.0;   // [1/s] the paper's gain, both observers
constexpr double kSettle = 5.0 / kGamma;  // the calibration's default settle times

// u linear from a at sample k0 to b at sample k1 (a == b: a hold).
struct Piece {
  int k0 = 0, k1 = 0;
  Eigen::VectorXd a, b;
  bool hold() const { return a == b; }
};

struct InputPlan {
  std::vector<Piece> pieces;
  int samples() const { return pieces.back().k1; }
  const Piece& At(double t) const {
    for (const Piece& p : pieces) {
      if (t < p.k1 * kDt - 1e-12) return p;
    }
    return pieces.back();
  }
  Eigen::VectorXd operator()(double t) const {
    const Piece& p = At(t);
    const double s = p.hold() ? 0.0 : (t - p.k0 * kDt) / ((p.k1 - p.k0) * kDt);
    return p.a + std::clamp(s, 0.0, 1.0) * (p.b - p.a);
  }
  // Resting: in a hold, at least kSettle after it began.
  bool Resting(double t) const {
    const Piece& p = At(t);
    return p.hold() && t - p.k0 * kDt >= kSettle - 1e-9;
  }
};

// Holds (u = 0, then three random levels, kHold each), then `motion` seconds of random
// ramps (0.2-0.8 s to a new level) and steps (to a new level, held 0.2-0.6 s: shorter than
// hold_settle + min_window = 9 / gamma = 0.9 s, so motion to the calibration). Levels
// uniform in [-0.06, 0.06] N m per input (the paper's u is 0.05): bending up to ~2 rad,
// peak speeds ~0.5 m/s. kHold = 8 s: the arm's creep (D / K = 1 s) has died out in the
// settled part of a hold (with 4 s holds it still leaks into the noise term: test 1b).
constexpr double kHold = 8.0;
InputPlan RandomPlan(unsigned seed, int nu, double motion) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> level(-0.06, 0.06), ramp(0.2, 0.8), hold(0.2, 0.6);
  std::bernoulli_distribution is_ramp(0.5);
  auto random_level = [&] {
    Eigen::VectorXd u(nu);
    for (int j = 0; j < nu; ++j) u[j] = level(rng);
    return u;
  };
  InputPlan plan;
  auto add = [&](double duration, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const int k0 = plan.pieces.empty() ? 0 : plan.pieces.back().k1;
    plan.pieces.push_back({k0, k0 + std::max(1, int(std::lround(duration / kDt))), a, b});
  };
  Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
  add(kHold, u, u);
  for (int i = 0; i < 3; ++i) {
    u = random_level();
    add(kHold, u, u);
  }
  const int end = plan.pieces.back().k1 + int(std::lround(motion / kDt));
  while (plan.pieces.back().k1 < end) {
    const Eigen::VectorXd next = random_level();
    if (is_ramp(rng)) {
      add(ramp(rng), u, next);
    } else {
      add(hold(rng), next, next);
    }
    u = next;
  }
  return plan;
}

// Model (1) contact-free under the plan, q with seeded white noise of kNoise.
SimulationLog SimulatePlan(const Model& model, const InputPlan& plan, unsigned seed,
                           double noise = kNoise) {
  Scenario sc;
  sc.name = "motion_covariance";
  sc.model = model;
  sc.input = [plan](double t) { return plan(t); };
  for (const Piece& p : plan.pieces) sc.breakpoints.push_back(p.k0 * kDt);
  sc.options.duration = (plan.samples() - 1) * kDt;
  sc.options.sample_period = kDt;
  sc.options.q_noise_std = noise;
  sc.options.seed = seed;
  return Simulate(sc);
}

EstimatorOptions ObserverOptionsFor(ObserverKind kind) {
  EstimatorOptions o;
  o.observer = kind;
  o.gamma0 = kGamma;
  o.localise = false;  // false events would only cost time here
  return o;
}

struct Nees {
  double moving = 0.0, resting = 0.0;  // mean d2 [x nq]
  int n_moving = 0, n_resting = 0;
};

// Mean d2 = tau_hat^T Sigma^-1 tau_hat (EstimatorOutput::detection.statistic) over the
// moving and the resting samples after kSettle, divided by nq.
Nees MeasureNees(const Model& model, const EstimatorOptions& o, const SimulationLog& log,
                 const InputPlan& plan) {
  Estimator est(model, o);
  Nees r;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    const EstimatorOutput& out =
        est.Update(log.t[k], log.q.row(k).transpose(), log.u.row(k).transpose());
    EXPECT_EQ(out.status, UpdateStatus::kOk);
    if (log.t[k] < kSettle) continue;
    if (plan.Resting(log.t[k])) {
      r.resting += out.detection.statistic;
      ++r.n_resting;
    } else {
      r.moving += out.detection.statistic;
      ++r.n_moving;
    }
  }
  r.moving /= r.n_moving * model.nq();
  r.resting /= r.n_resting * model.nq();
  return r;
}

// The Monte Carlo of test 1, run once for the tests that read it: per observer (constant
// gain, momentum) and with / without the motion term, the mean over the evaluation seeds.
struct NeesStudy {
  Nees result[2][2];  // [momentum][motion_term]
};
const NeesStudy& RunNeesStudy() {
  static const NeesStudy study = [] {
    NeesStudy s;
    const Model model = MakePaperSimulationModel();
    // One calibration seed, five evaluation seeds (each 16 s of holds + 8 s of motion):
    // per seed ~950 moving and ~1400 resting samples, i.e. ~80 and ~120 correlation times
    // 1 / gamma; over 5 seeds the mean NEES of chi-square(6)-like samples has a relative
    // standard error of a few %, well inside the [0.5, 2] band, while the seeds differ in
    // postures and motions (the seed-to-seed spread is what the band has to cover).
    const InputPlan cal_plan = RandomPlan(1, model.nu(), 8.0);
    const SimulationLog cal = SimulatePlan(model, cal_plan, 1);
    EXPECT_TRUE(cal.ok) << cal.error;
    std::vector<InputPlan> plans;
    std::vector<SimulationLog> logs;
    for (unsigned seed = 2; seed <= 6; ++seed) {
      plans.push_back(RandomPlan(seed, model.nu(), 8.0));
      logs.push_back(SimulatePlan(model, plans.back(), seed));
      EXPECT_TRUE(logs.back().ok) << logs.back().error;
    }
    for (const int momentum : {0, 1}) {
      for (const int motion_term : {1, 0}) {
        EstimatorOptions o =
            ObserverOptionsFor(momentum ? ObserverKind::kMomentum : ObserverKind::kConstant);
        CovarianceCalibrationOptions co;
        co.u_tolerance = 1e-9;  // u in N m: any change ends a hold
        co.motion_term = motion_term;
        const CovarianceCalibration c =
            CalibrateEstimatorCovariance(model, o, cal.t, cal.q, cal.u, co);
        EXPECT_EQ(c.model.has_motion_term(), bool(motion_term));
        o.covariance = c.model;
        Nees& mean = s.result[momentum][motion_term];
        const Nees self = MeasureNees(model, o, cal, cal_plan);
        std::printf("%s, motion term %s: calibration log NEES moving %.3f resting %.3f x nq\n",
                    momentum ? "momentum" : "constant", motion_term ? "on" : "off", self.moving,
                    self.resting);
        for (size_t i = 0; i < logs.size(); ++i) {
          const Nees r = MeasureNees(model, o, logs[i], plans[i]);
          std::printf("  seed %zu: moving %.3f (%d samples) resting %.3f (%d) x nq\n", i + 2,
                      r.moving, r.n_moving, r.resting, r.n_resting);
          mean.moving += r.moving / logs.size();
          mean.resting += r.resting / logs.size();
        }
        std::printf("  mean over seeds 2-6: moving %.3f resting %.3f x nq\n", mean.moving,
                    mean.resting);
      }
    }
    return s;
  }();
  return study;
}

// 1a. NEES in motion. Calibrated on seed 1 (holds, then 8 s of motion), evaluated on seeds
// 2-6: with the motion term the mean d2 over the MOVING samples is within [0.5, 2] nq for
// both observers, and without it (calibrated on the same log) the quasi-static observer's
// moving NEES is further from nq (|log(NEES / nq)| larger): the term is what carries the
// calibration's motion to the evaluation. Fails when the motion term is not added online
// (Estimator without MotionFeatures: Sigma in motion = the rest value, NEES >> 2 nq), when
// the features differ between calibration and estimator (another filter or gain), or when
// the fit's gains are wrong by a large factor. The band [0.5, 2] is the brief's: wide
// enough for seed-to-seed spread of postures and motions (1.14..1.54 nq between seeds
// here, constant gain), narrow enough that a factor-2 error in Sigma fails. Measured
// (Release, 8 s holds): constant 1.33 with the term, 2.88 without; momentum 1.63 with,
// 3.81 without.
TEST(MotionCovariance, MovingNeesNearNqWithTheMotionTerm) {
  const NeesStudy& s = RunNeesStudy();
  for (const int momentum : {0, 1}) {
    const Nees& with = s.result[momentum][1];
    EXPECT_GE(with.moving, 0.5) << "momentum " << momentum;
    EXPECT_LE(with.moving, 2.0) << "momentum " << momentum;
  }
  const double with = std::abs(std::log(s.result[0][1].moving));
  const double without = std::abs(std::log(s.result[0][0].moving));
  EXPECT_GT(without, with) << "constant gain: moving NEES " << s.result[0][0].moving
                           << " x nq without the motion term, " << s.result[0][1].moving
                           << " with";
}

// 1b. With the motion term the RESTING NEES (settled holds, >= 5 / gamma after the hold
// began) is within [0.5, 2] nq too: Sigma at rest is the rest diagonal. Failed (0.14 nq
// constant, 0.08 nq momentum) when FitModelError fitted Sigma_model as the free intercept
// of tau_i^2 - noise on (1, h_v, h_a) over all samples: the intercept took up the motion's
// mean level (Sigma at rest ~6x the rest moment). Now 0.52 nq (constant) and 0.79 nq
// (momentum), seeds 2-6. The constant-gain margin is small: the noise term, estimated
// within the hold windows, still carries the arm's creep (D / K = 1 s) as well as the
// noise (with 4 s holds the resting NEES was 0.47 nq, with 8 s 0.52: the calibration
// needs holds long against the arm's own settling, not only 9 / gamma).
TEST(MotionCovariance, RestingNeesNearNqWithTheMotionTerm) {
  const NeesStudy& s = RunNeesStudy();
  for (const int momentum : {0, 1}) {
    const Nees& with = s.result[momentum][1];
    EXPECT_GE(with.resting, 0.5) << "momentum " << momentum;
    EXPECT_LE(with.resting, 2.0) << "momentum " << momentum;
  }
}

// 2a. The Estimator's kMomentum is MomentumObserver(model, gamma0, velocity_filter) driven
// by hand with q only (Reset at the first sample, then Update), sample for sample and bit
// for bit, on a model-(1) log in motion with noise; its Estimate carries qhat = q and
// qhat_dot = the filter's velocity. Exact: the same operations in the same order. Fails
// when the Estimator uses another gain or filter, feeds the true velocity overload, resets
// twice, or leaves a GP-free correction installed.
TEST(MotionCovariance, EstimatorMomentumEqualsMomentumObserverByHand) {
  const Model model = MakePaperSimulationModel();
  const InputPlan plan = RandomPlan(7, model.nu(), 4.0);
  const SimulationLog log = SimulatePlan(model, plan, 7);
  ASSERT_TRUE(log.ok) << log.error;
  EstimatorOptions o = ObserverOptionsFor(ObserverKind::kMomentum);
  o.velocity_filter.bandwidth = 40.0;  // not the default: the option must reach the observer
  o.velocity_filter.zeta = 0.9;
  Estimator est(model, o);
  ASSERT_NE(est.momentum_observer(), nullptr);
  EXPECT_EQ(est.observer(), nullptr);
  MomentumObserverOptions mo;
  mo.velocity_filter = o.velocity_filter;
  MomentumObserver obs(model, kGamma, mo);
  Eigen::VectorXd q, u;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    q = log.q.row(k).transpose();
    u = log.u.row(k).transpose();
    const EstimatorOutput& out = est.Update(log.t[k], q, u);
    const UpdateStatus st = k == 0 ? obs.Reset(log.t[k], q, u) : obs.Update(log.t[k], q, u);
    ASSERT_EQ(st, UpdateStatus::kOk);
    ASSERT_EQ(out.status, st) << "k " << k;
    ASSERT_EQ(out.estimate->tau_hat, obs.tau_hat()) << "k " << k;
    ASSERT_EQ(out.estimate->qhat, q) << "k " << k;
    ASSERT_EQ(out.estimate->qhat_dot, obs.velocity_filter().qd()) << "k " << k;
    ASSERT_EQ(out.estimate->gamma, kGamma);
  }
  // Not vacuous: the arm moved and the estimate is not identically zero.
  EXPECT_GT(obs.velocity_filter().qd().norm() + log.qd.cwiseAbs().maxCoeff(), 0.1);
  EXPECT_GT(obs.tau_hat().norm(), 0.0);
}

// 2b. On model (1), the hanging paper robot at rest (u = 0) with the paper's load step
// (0.25 N per coordinate) at ts = 0.5 s, noise-free, 100 Hz, through the Estimator: the
// first-order closed form tau_hat' = gamma (tau_ext - tau_hat) (the rigid-robot result,
// momentum_observer_test.cc) in the properties the velocity filter's delay
// delta = 2 zeta / w = 0.04 s leaves intact (momentum_observer.h): the mean delay
// int (1 - tau_hat / tau_ext) dt is 1/gamma (the delayed velocity terms integrate to the
// same change of q) within 2 % per coordinate; the 63 % rise comes between 1/gamma and
// 1/gamma + delta (only B qd, D qd, C^T qd are delayed, K q and G are not); and at rest
// (the last second, 6.5 s after the step) the estimate is the load within 1e-4 N (the creep,
// D / K = 1 s, leaves velocities ~e^-6.5 of the transient's). Pointwise the closed form is
// NOT followed within a small band: the load step sets the arm swinging and the delayed
// qd_f misstates B qd during the swing (measured max |tau_hat - ref| 0.059 N of 0.25 N,
// 0.017 N still at 5 / gamma), so the test uses these integral and timing properties.
// Fails for a quasi-static observer in its place (dynamic cross-talk from the swing: rest
// is reached, but the mean delay and rise differ), a wrong gain (gamma off by 5 % moves the
// mean delay by 5 %), a filter with a longer delay (rise beyond 1/gamma + delta) or none.
TEST(MotionCovariance, EstimatorMomentumFollowsClosedFormOnModel1) {
  constexpr double kTs = 0.5;
  Scenario sc = MakeSimulation1(Simulation1NominalLoad(), kTs, 8.0);
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(sc.model.nu());
  sc.input = [u0](double) { return u0; };
  sc.options.sample_period = kDt;
  const SimulationLog log = Simulate(sc);
  ASSERT_TRUE(log.ok) << log.error;
  const EstimatorOptions o = ObserverOptionsFor(ObserverKind::kMomentum);
  Estimator est(sc.model, o);
  const double delta = o.velocity_filter.GroupDelay();
  const int n = static_cast<int>(log.t.size()), nq = sc.model.nq();
  Eigen::MatrixXd tau_hat(n, nq);
  for (int k = 0; k < n; ++k) {
    const EstimatorOutput& out =
        est.Update(log.t[k], log.q.row(k).transpose(), log.u.row(k).transpose());
    ASSERT_EQ(out.status, UpdateStatus::kOk);
    tau_hat.row(k) = out.estimate->tau_hat.transpose();
  }
  for (int i = 0; i < nq; ++i) {
    const double load = log.tau_ext(n - 1, i);
    double mean_delay = 0.0, rise = -1.0, rest = 0.0;
    for (int k = 1; k < n; ++k) {
      if (log.t[k - 1] >= kTs - 1e-12) {
        mean_delay += 0.5 * kDt * (2.0 - (tau_hat(k, i) + tau_hat(k - 1, i)) / load);
      }
      const double target = (1.0 - std::exp(-1.0)) * load;
      if (rise < 0 && log.t[k] > kTs && tau_hat(k, i) / target >= 1.0) {
        const double a = (target - tau_hat(k - 1, i)) / (tau_hat(k, i) - tau_hat(k - 1, i));
        rise = log.t[k - 1] + a * kDt - kTs;
      }
      if (k >= n - 100) rest = std::max(rest, std::abs(tau_hat(k, i) - load));
    }
    std::printf("coordinate %d: mean delay %.4f s (1/gamma %.4f), 63%% rise %.4f s (1/gamma + "
                "delta %.4f), rest error %.2e N\n",
                i, mean_delay, 1.0 / kGamma, rise, 1.0 / kGamma + delta, rest);
    EXPECT_NEAR(mean_delay, 1.0 / kGamma, 0.02 / kGamma) << "coordinate " << i;
    EXPECT_GT(rise, 1.0 / kGamma) << "coordinate " << i;
    EXPECT_LT(rise, 1.0 / kGamma + delta) << "coordinate " << i;
    EXPECT_LT(rest, 1e-4) << "coordinate " << i;
  }
}

// A holds-only log (u = 0 and three levels, kHold each, no motion part) of model (1).
struct HoldsLog {
  InputPlan plan;
  SimulationLog log;
};
HoldsLog MakeHoldsLog(const Model& model) {
  HoldsLog h;
  h.plan = RandomPlan(11, model.nu(), 0.0);
  h.log = SimulatePlan(model, h.plan, 11);
  return h;
}

// 3. A log without motion: outside its settled holds it has 3 x 5 / gamma = 1.5 s (the
// unsettled starts of the holds after the first), less than the 20 / gamma = 2 s the motion
// term needs: CalibrateEstimatorCovariance refuses it (InputError, saying what is missing)
// with motion_term = true and accepts it with motion_term = false, giving a model without
// a motion term whose Sigma_model is the old fit, diag(M - Sigma_noise) clipped at 0 (M
// the second moment about zero of tau_hat after the settle time, computed here from an
// independent run of the observer), with off-diagonals 0, W = 2 Sigma_noise / gamma, and
// the same model as CalibrateTauCovariance without features (the pre-issue-18 entry).
// Exact (==): the same sums. Fails when motion is counted from anything but the holds
// (e.g. the whole log), when motion_term = false still fits (or requires) the term, or
// when the fit without features is no longer the clipped diagonal.
TEST(MotionCovariance, CalibrationRefusesALogWithoutMotion) {
  const Model model = MakePaperSimulationModel();
  const HoldsLog h = MakeHoldsLog(model);
  ASSERT_TRUE(h.log.ok) << h.log.error;
  for (const ObserverKind kind : {ObserverKind::kConstant, ObserverKind::kMomentum}) {
    const EstimatorOptions o = ObserverOptionsFor(kind);
    CovarianceCalibrationOptions co;
    co.u_tolerance = 1e-9;
    try {
      CalibrateEstimatorCovariance(model, o, h.log.t, h.log.q, h.log.u, co);
      ADD_FAILURE() << ObserverKindName(kind) << ": a log without motion was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("motion term"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("the log has 1.5"), std::string::npos) << e.what();
    }
    co.motion_term = false;
    const CovarianceCalibration c =
        CalibrateEstimatorCovariance(model, o, h.log.t, h.log.q, h.log.u, co);
    EXPECT_FALSE(c.model.has_motion_term());
    EXPECT_EQ(c.model.motion_gain.size(), 0);
    EXPECT_EQ(c.windows, 4);
    // The observer's run, independently.
    Estimator est(model, o);
    const int nq = model.nq();
    Eigen::MatrixXd tau_hat(h.log.t.size(), nq);
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nq, nq);
    int n = 0;
    for (Eigen::Index k = 0; k < h.log.t.size(); ++k) {
      tau_hat.row(k) = est.Update(h.log.t[k], h.log.q.row(k).transpose(),
                                  h.log.u.row(k).transpose())
                           .estimate->tau_hat.transpose();
      if (h.log.t[k] - h.log.t[0] < kSettle) continue;
      const Eigen::VectorXd e = tau_hat.row(k).transpose();
      M += e * e.transpose();
      ++n;
    }
    M /= n;
    EXPECT_EQ(c.samples, n);
    EXPECT_EQ(c.second_moment, M);
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(nq, nq);
    double clipped = 0.0;
    for (int i = 0; i < nq; ++i) {
      const double r = M(i, i) - c.noise_cov(i, i);
      expected(i, i) = std::max(r, 0.0);
      clipped += std::max(-r, 0.0);
    }
    EXPECT_EQ(c.model.model_error, expected) << ObserverKindName(kind);
    EXPECT_EQ(c.clipped_trace, clipped);
    EXPECT_EQ(c.model.noise_intensity, 2.0 * c.noise_cov / kGamma);
    std::printf("%s, holds only: Sigma_model diag %s, clipped trace %.3e\n",
                ObserverKindName(kind),
                [&] {
                  std::string s;
                  char b[32];
                  for (int i = 0; i < nq; ++i) {
                    std::snprintf(b, sizeof b, " %.3e", expected(i, i));
                    s += b;
                  }
                  return s;
                }().c_str(),
                clipped);
    const CovarianceCalibration old = CalibrateTauCovariance(
        h.log.t, h.log.u, tau_hat, Eigen::MatrixXd(h.log.t.size(), 0), kGamma, co);
    EXPECT_EQ(old.model.model_error, c.model.model_error);
    EXPECT_EQ(old.model.noise_intensity, c.model.noise_intensity);
    EXPECT_FALSE(old.model.has_motion_term());
  }
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("motion_covariance_test_" + name))
      .string();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

// A model with a motion term whose numbers need all 17 digits.
TauCovarianceModel MotionModel(int nq) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> r(0.0, 1.0);
  TauCovarianceModel m;
  m.gamma = 7.0 / 3.0;
  Eigen::MatrixXd a(nq, nq);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = r(rng) / 3.0;
  m.noise_intensity = a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(nq, nq);
  m.model_error = Eigen::MatrixXd::Zero(nq, nq);
  for (int i = 0; i < nq; ++i) m.model_error(i, i) = r(rng) * 1e-3;
  m.use_gp_variance = false;
  m.gp_variance_scale = 0.35;
  m.motion_gain.resize(nq, 2);
  for (Eigen::Index i = 0; i < m.motion_gain.size(); ++i) m.motion_gain.data()[i] = r(rng) / 7.0;
  m.motion_gain(1, 0) = 0.0;      // the fit's clipped gains
  m.motion_gain(2, 1) = 1e-300;   // tiny but valid
  m.motion_filter.bandwidth = 100.0 / 3.0;
  m.motion_filter.zeta = 0.7;
  return m;
}

// 4a. FormatCovarianceJson / ReadCovarianceFile round-trip a model with a motion term
// exactly (every double, the filter, the flags), and one without it stays without. Exact:
// the JSON writer prints the shortest representation that reads back to the same double.
// Fails when a field is not written or not read (motion_gain, the filter's bandwidth or
// zeta), when the gains are transposed (c_v and c_a swapped), or when precision is lost.
TEST(MotionCovariance, CovarianceFileRoundTripsTheMotionTerm) {
  const int nq = 6;
  const TauCovarianceModel m = MotionModel(nq);
  std::string error;
  ASSERT_TRUE(m.IsValid(&error)) << error;
  const std::string path = TempPath("round_trip.json");
  WriteFile(path, FormatCovarianceJson(m));
  const TauCovarianceModel r = ReadCovarianceFile(path, nq);
  EXPECT_EQ(r.gamma, m.gamma);
  EXPECT_EQ(r.noise_intensity, m.noise_intensity);
  EXPECT_EQ(r.model_error, m.model_error);
  EXPECT_EQ(r.use_gp_variance, m.use_gp_variance);
  EXPECT_EQ(r.gp_variance_scale, m.gp_variance_scale);
  ASSERT_TRUE(r.has_motion_term());
  EXPECT_EQ(r.motion_gain, m.motion_gain);
  EXPECT_EQ(r.motion_filter.bandwidth, m.motion_filter.bandwidth);
  EXPECT_EQ(r.motion_filter.zeta, m.motion_filter.zeta);
  // Without a motion term: none read back.
  TauCovarianceModel plain = m;
  plain.motion_gain.resize(0, 0);
  WriteFile(path, FormatCovarianceJson(plain));
  EXPECT_FALSE(ReadCovarianceFile(path, nq).has_motion_term());
  std::filesystem::remove(path);
}

// 4b. A motion_gain of the wrong shape (too few rows, a row of 3, not an array) or with a
// negative entry is an InputError whose message names motion_gain (what() reads
// "FILE: FIELD: MESSAGE"), and a motion_gain without the filter's fields names the missing
// field. Fails when a malformed gain is read silently (sizes then CHECK-fail online, or a
// negative gain makes Sigma indefinite in motion).
TEST(MotionCovariance, CovarianceFileRefusesABadMotionGain) {
  const int nq = 6;
  const TauCovarianceModel m = MotionModel(nq);
  const std::string good = FormatCovarianceJson(m);
  const std::string path = TempPath("bad.json");
  auto message = [&](const std::string& text) -> std::string {
    WriteFile(path, text);
    try {
      ReadCovarianceFile(path, nq);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  // Replaces the motion_gain array (the text between "motion_gain": and the next key).
  auto with_gain = [&](const std::string& gain) {
    const size_t a = good.find("\"motion_gain\":");
    const size_t b = good.find("\"motion_gain_units\"");
    EXPECT_NE(a, std::string::npos);
    EXPECT_NE(b, std::string::npos);
    return good.substr(0, a) + "\"motion_gain\": " + gain + ",\n  " + good.substr(b);
  };
  ASSERT_EQ(message(good), "");
  std::string rows5 = "[", row3 = "[", negative = "[";
  for (int i = 0; i < nq; ++i) {
    const std::string sep = i ? ", " : "";
    if (i < 5) rows5 += sep + "[0.1, 0.2]";
    row3 += sep + (i == 2 ? "[0.1, 0.2, 0.3]" : "[0.1, 0.2]");
    negative += sep + (i == 4 ? "[0.1, -0.2]" : "[0.1, 0.2]");
  }
  rows5 += "]", row3 += "]", negative += "]";
  ASSERT_EQ(message(with_gain("[" + std::string("[0.1, 0.2], [0.3, 0.4], [0.5, 0.6], [0.7, 0.8], "
                                                "[0.9, 1.0], [1.1, 1.2]") + "]")),
            "");  // the splice itself is sound
  for (const std::string& bad : {rows5, row3, negative, std::string("0.5"),
                                 std::string("[[0.1, \"x\"], [0.1, 0.2], [0.1, 0.2], [0.1, 0.2], "
                                             "[0.1, 0.2], [0.1, 0.2]]")}) {
    const std::string msg = message(with_gain(bad));
    EXPECT_NE(msg.find("motion_gain"), std::string::npos) << bad << " -> '" << msg << "'";
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
  }
  // motion_gain without the filter it was computed with.
  std::string no_filter = good;
  const size_t f = no_filter.find("\"motion_filter_zeta\"");
  ASSERT_NE(f, std::string::npos);
  no_filter.replace(f, std::string("\"motion_filter_zeta\"").size(), "\"zeta_renamed\"");
  EXPECT_NE(message(no_filter).find("motion_filter_zeta"), std::string::npos) << message(no_filter);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace softdob
