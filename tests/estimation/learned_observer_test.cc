// Issue 5: the learned observer (eqs. 13/14, sign corrected), Algorithm 1 and Theorem 3.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>
#include <memory>
#include <random>

#include "estimation/algorithm1.h"
#include "estimation/learned_observer.h"
#include "estimation/theorem3_monte_carlo.h"
#include "problems/dynamics.h"
#include "problems/errors.h"
#include "tests/estimation/test_util.h"

namespace softdob {
namespace {

using testing::PaperInput;
using testing::PaperLoad;
using testing::PaperModel;

// An unmodelled term of the "real" robot, model (13): smooth in q, a stiffness error
// and a cross-coupling, [N].
void TruePsi(const Eigen::VectorXd& q, Eigen::VectorXd* psi) {
  const int n = static_cast<int>(q.size());
  psi->resize(n);
  for (int i = 0; i < n; ++i) {
    (*psi)[i] = -0.4 * q[i] + 0.05 * std::sin(3.0 * q[(i + 1) % n]) + 0.02;
  }
}

// Model (13) without noise: D q' = -K q - G(q) + A(q) u + Psi(q) + tau_ext, by RK4 with
// step h, sampled every `every` steps (with white noise W: estimation/theorem3_monte_carlo.h).
struct Plant13 {
  const Model& model;
  std::function<Eigen::VectorXd(double)> u, tau_ext;

  Eigen::VectorXd Rate(const Eigen::VectorXd& q, double t, DynamicsWorkspace* ws) const {
    Eigen::VectorXd G, psi, elastic;
    Eigen::MatrixXd A;
    CalcGravityForces(model, q, ws, &G);
    CalcActuationMatrix(model, q, ws, &A);
    TruePsi(q, &psi);
    Eigen::VectorXd f = -model.stiffness * q - G + A * u(t) + psi + tau_ext(t);
    return model.damping.llt().solve(f);
  }

  void Run(double duration, double h, int every, Eigen::VectorXd* t_out,
           Eigen::MatrixXd* q_out, Eigen::MatrixXd* u_out) const {
    const int nq = model.nq();
    const long steps = std::lround(duration / h);
    const long n = steps / every + 1;
    t_out->resize(n);
    q_out->resize(n, nq);
    u_out->resize(n, model.nu());
    DynamicsWorkspace ws;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
    long row = 0;
    for (long k = 0; k <= steps; ++k) {
      const double t = k * h;
      if (k % every == 0) {
        (*t_out)[row] = t;
        q_out->row(row) = q.transpose();
        u_out->row(row) = u(t).transpose();
        ++row;
      }
      if (k == steps) break;
      // Inputs evaluated just inside the step (steps in u at sample times).
      const double ti = t + 1e-9;
      const Eigen::VectorXd k1 = Rate(q, ti, &ws);
      const Eigen::VectorXd k2 = Rate(q + 0.5 * h * k1, ti + 0.5 * h, &ws);
      const Eigen::VectorXd k3 = Rate(q + 0.5 * h * k2, ti + 0.5 * h, &ws);
      const Eigen::VectorXd k4 = Rate(q + h * k3, t + h - 1e-9, &ws);
      q += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
};

std::shared_ptr<ModelCorrection> ExactPsi(const Model& m) {
  return std::make_shared<FunctionCorrection>(
      m.nq(), m.nu(),
      [](const Eigen::VectorXd& q, const Eigen::VectorXd&, Eigen::VectorXd* psi) {
        TruePsi(q, psi);
      });
}

TEST(LearnedObserver, ExactPsiRemovesTheBiasToIntegratorTolerance) {
  const Model m = PaperModel();
  Plant13 plant{m, [](double) { return PaperInput(); },
                [](double t) { return t >= 15.0 - 1e-12 ? PaperLoad() : Eigen::VectorXd::Zero(6).eval(); }};
  Eigen::VectorXd t;
  Eigen::MatrixXd q, u;
  plant.Run(30.0, 1e-3, 10, &t, &q, &u);
  const Eigen::Index last = t.size() - 1;
  Eigen::VectorXd psi_end;
  TruePsi(q.row(last).transpose(), &psi_end);

  for (int variable = 0; variable < 2; ++variable) {
    std::unique_ptr<DisturbanceObserver> nominal, learned;
    if (variable) {
      nominal = MakeVariableGainObserver(m, VariableGainParams{});
      learned = MakeLearnedVariableGainObserver(m, VariableGainParams{}, ExactPsi(m));
    } else {
      nominal = MakeConstantGainObserver(m, 10.0);
      learned = MakeLearnedConstantGainObserver(m, 10.0, ExactPsi(m));
    }
    const EstimateLog en = RunObserver(nominal.get(), t, q, u);
    const EstimateLog el = RunObserver(learned.get(), t, q, u);
    ASSERT_EQ(el.rejected, 0);
    const Eigen::VectorXd bias_nominal = en.tau_hat.row(last).transpose() - PaperLoad();
    const Eigen::VectorXd err_learned = el.tau_hat.row(last).transpose() - PaperLoad();
    // Without Psi_hat the estimate is biased by Psi(q) itself ...
    EXPECT_LT((bias_nominal - psi_end).norm(), 1e-6) << "variable=" << variable;
    EXPECT_GT(bias_nominal.norm(), 1e-2);
    // ... with Psi_hat = Psi the bias is gone (RK4 at 1e-3 s: ~1e-10).
    EXPECT_LT(err_learned.norm(), 1e-7) << "variable=" << variable;
    // Before the load, too (t = 14.9 s).
    EXPECT_LT(el.tau_hat.row(1490).norm(), 1e-7);
  }
}

TEST(LearnedObserver, CorrectedSignConvergesToTheLoad) {
  // Eq. (14) as printed, tau_hat = gamma D (qhat - q), is the observer with gamma -> -gamma,
  // whose error grows like e^{+gamma t}. The factories use (q - qhat): after 3 s (30 time
  // constants) tau_hat has converged to tau_ext, with its sign, up to what the sampling
  // leaves. Eq. (7) leaves e^{-gamma t} |tau_ext| = 1e-13 |tau_ext|; the observer sees q
  // through its first-order hold, whose error q_lin - q has the mean -q'' h^2 / 12 over a
  // sample (h = 0.01 s), and tau_hat = gamma D (q - qhat) turns that into an error of
  // ~gamma D |q''| h^2 / 12 (the plant still moves: q'' ~ 2.5e-3 m/s^2 at 3 s, ~6e-7 N;
  // measured equal to it within 0.1 %). Allowed: 1.5 times that (the model's own
  // stiffness enters at K / (gamma D) = 10 %), not 10 % of the load.
  const Model m = PaperModel();
  const double gamma = 10.0;
  Plant13 plant{m, [](double) { return Eigen::VectorXd::Zero(6).eval(); },
                [](double) { return PaperLoad(); }};
  Eigen::VectorXd t;
  Eigen::MatrixXd q, u;
  plant.Run(3.0, 1e-3, 10, &t, &q, &u);
  auto obs = MakeLearnedConstantGainObserver(m, gamma, ExactPsi(m));
  const EstimateLog e = RunObserver(obs.get(), t, q, u);
  ASSERT_EQ(e.rejected, 0);
  const Eigen::Index n = t.size() - 1;
  const double h = t[1] - t[0];
  const Eigen::VectorXd last = e.tau_hat.row(n).transpose();
  const double q_dd = (q.row(n) - 2 * q.row(n - 1) + q.row(n - 2)).norm() / (h * h);
  const double D = m.damping.norm() / std::sqrt(6.0);  // 3 I: its one value
  ASSERT_NEAR(D, m.damping(0, 0), 1e-12);
  const double bound = 1.5 * gamma * D * q_dd * h * h / 12 +
                       std::exp(-gamma * t[n]) * PaperLoad().norm();
  EXPECT_LT((last - PaperLoad()).norm(), bound) << "q'' " << q_dd;
  EXPECT_GT(bound, 1e-8);  // the bound is the hold error's, not a roundoff's
}

// A program of input holds [0, 10), [10, 20), ... on the paper robot with model (13).
struct HoldLog {
  Eigen::VectorXd t;
  Eigen::MatrixXd q, u;
};
HoldLog RunHolds(const std::vector<Eigen::VectorXd>& holds, double hold_time,
                 bool ramp_last = false) {
  const Model m = PaperModel();
  auto input = [holds, hold_time, ramp_last](double t) {
    int k = std::min<int>(static_cast<int>(t / hold_time), static_cast<int>(holds.size()) - 1);
    if (ramp_last && k == static_cast<int>(holds.size()) - 1) {
      return Eigen::VectorXd(holds[k] * (1.0 + 0.05 * (t - k * hold_time)));
    }
    return holds[k];
  };
  Plant13 plant{m, input, [](double) { return Eigen::VectorXd::Zero(6).eval(); }};
  HoldLog log;
  plant.Run(hold_time * holds.size(), 1e-3, 10, &log.t, &log.q, &log.u);
  return log;
}

Algorithm1Options TestOptions() {
  Algorithm1Options o;
  // The plant's slowest mode is ~1 s: after 4..5 s of a hold ||q'|| < 1e-4 m/s.
  o.qhat_dot_threshold = 1e-4;
  o.dwell_time = 1.0;
  o.u_tolerance = 1e-9;
  o.gp.fit.restarts = 1;
  o.gp.fit.max_iterations = 50;
  return o;
}

std::vector<Eigen::VectorXd> FourHolds() {
  std::vector<Eigen::VectorXd> h;
  h.push_back(Eigen::VectorXd::Zero(6));
  h.push_back(PaperInput());
  h.push_back(-PaperInput());
  Eigen::VectorXd u3(6);
  u3 << 0.05, 0.05, 0.0, 0.05, -0.03, 0.0;
  h.push_back(u3);
  return h;
}

TEST(Algorithm1, AppendsOncePerHoldAtSteadyStateWithTheModelError) {
  const Model m = PaperModel();
  const HoldLog log = RunHolds(FourHolds(), 10.0);
  Algorithm1Trainer trainer(m, 10.0, TestOptions());
  const TrainingResult r = RunAlgorithm1(&trainer, log.t, log.q, log.u);
  ASSERT_EQ(r.samples.size(), 4u);
  ASSERT_TRUE(trainer.gp()->conditioned());
  EXPECT_EQ(trainer.gp()->num_samples(), 4);
  for (size_t i = 0; i < r.samples.size(); ++i) {
    const TrainingSample& s = r.samples[i];
    // One per hold, at least a dwell time after the hold began, and the test held.
    EXPECT_EQ(static_cast<int>(s.t / 10.0), static_cast<int>(i));
    EXPECT_GE(s.t - 10.0 * i, 1.0);
    EXPECT_EQ(r.steady[r.sample_rows[i]], 1);
    // Contact-free steady state: the target tau_hat + Psi_hat(q) is Psi(q).
    Eigen::VectorXd psi;
    TruePsi(s.q, &psi);
    EXPECT_LT((s.y - psi).norm(), 1e-4) << "sample " << i;
  }
  // Rows flagged steady all have ||qhat'|| under the threshold: recheck on the estimates
  // by finite differences of qhat.
  for (Eigen::Index k = 1; k < log.t.size(); ++k) {
    if (r.steady[k] == 0) continue;
    const double qd = (r.estimates.qhat.row(k) - r.estimates.qhat.row(k - 1)).norm() / 0.01;
    EXPECT_LT(qd, 1.2e-4) << "row " << k;
  }
}

TEST(Algorithm1, NothingIsAppendedOutsideTheTrainingPhase) {
  const Model m = PaperModel();
  const HoldLog log = RunHolds(FourHolds(), 10.0);
  Algorithm1Trainer trainer(m, 10.0, TestOptions());
  trainer.set_training(false);
  const TrainingResult r = RunAlgorithm1(&trainer, log.t, log.q, log.u);
  EXPECT_TRUE(r.samples.empty());
  EXPECT_FALSE(trainer.gp()->conditioned());
  // The detector still runs (steady state was seen) but appended nothing.
  EXPECT_GT(r.steady.sum(), 0);
}

TEST(Algorithm1, NoAppendWhileMovingOrWhileTheInputChanges) {
  const Model m = PaperModel();
  // Holds shorter than the observer's settling + dwell: never steady.
  {
    Algorithm1Options o = TestOptions();
    o.dwell_time = 3.0;
    const HoldLog log = RunHolds(FourHolds(), 2.5);
    Algorithm1Trainer trainer(m, 10.0, o);
    EXPECT_TRUE(RunAlgorithm1(&trainer, log.t, log.q, log.u).samples.empty());
  }
  // The last "hold" is a slow ramp of u: qhat' is small but u is not constant.
  {
    std::vector<Eigen::VectorXd> h = {Eigen::VectorXd::Zero(6), PaperInput()};
    const HoldLog log = RunHolds(h, 10.0, /*ramp_last=*/true);
    Algorithm1Trainer trainer(m, 10.0, TestOptions());
    const TrainingResult r = RunAlgorithm1(&trainer, log.t, log.q, log.u);
    ASSERT_EQ(r.samples.size(), 1u);  // the rest hold only
    EXPECT_LT(r.samples[0].t, 10.0);
  }
}

// Issue 19's scale-free eps: on a hold program with white mocap noise (0.2 and 0.8 mm), eps
// is 3 x the median filtered ||qhat'||, so it scales with the log's own level at rest (4x the noise:
// within [3.2, 4.8]x the eps; catches a fixed m/s or a percentile of the motion), the eps
// found lets Algorithm 1 find every hold of the noisier log (catches a threshold below the
// rest level: none found), a log that never holds is flagged not separated (its median is
// motion), and a log shorter than the observer's 5 / gamma0 s is refused.
TEST(Algorithm1, SteadyStateThresholdFromTheLogsOwnMotion) {
  const Model m = PaperModel();
  // Holds of 30 s (the slowest mode ~1 s): still most of the time, as a training log is.
  const HoldLog clean = RunHolds(FourHolds(), 30.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::MatrixXd white = Eigen::MatrixXd::NullaryExpr(clean.q.rows(), clean.q.cols(), [&] { return n01(rng); });
  Algorithm1Options o = TestOptions();
  o.qhat_dot_filter_time = 0.5;
  const double gamma0 = 10.0;
  const SteadyStateThreshold a =
      SteadyStateThresholdFromData(m, gamma0, o, clean.t, clean.q + 2e-4 * white, clean.u);
  const SteadyStateThreshold b =
      SteadyStateThresholdFromData(m, gamma0, o, clean.t, clean.q + 8e-4 * white, clean.u);
  EXPECT_DOUBLE_EQ(a.eps, kSteadyStateRestMultiple * a.rest);
  EXPECT_TRUE(a.separated && b.separated);
  EXPECT_GT(b.eps / a.eps, 3.2);
  EXPECT_LT(b.eps / a.eps, 4.8);
  EXPECT_NEAR(a.rows, clean.t.size() - 50, 1);  // every row after the first 5 / gamma0 = 0.5 s
  o.qhat_dot_threshold = b.eps;
  Algorithm1Trainer trainer(m, gamma0, o);
  EXPECT_EQ(RunAlgorithm1(&trainer, clean.t, clean.q + 8e-4 * white, clean.u).samples.size(), 4u);
  // Never still: a slow sine of the input the whole log.
  Plant13 plant{m, [](double t) { return Eigen::VectorXd(PaperInput() * std::sin(0.8 * t)); },
                [](double) { return Eigen::VectorXd::Zero(6).eval(); }};
  Eigen::VectorXd t;
  Eigen::MatrixXd Q, U;
  plant.Run(20.0, 1e-3, 10, &t, &Q, &U);
  EXPECT_FALSE(SteadyStateThresholdFromData(m, gamma0, o, t, Q, U).separated);
  EXPECT_THROW(SteadyStateThresholdFromData(m, gamma0, o, t.head(40), Q.topRows(40), U.topRows(40)),
               InputError);
}

// Issue 19's noise priors: the GP the trainer makes has its q length scales floored at 3 sd
// and output j's noise variance at (gamma0 D diag(sd^2) D^T)_jj, here with a full D (a
// wrong extraction of the diagonal, e.g. of a column, gives other numbers or negatives).
TEST(Algorithm1, NoisePriorsAreTheDiagonalOfTheNoiseThroughTheObserver) {
  Model m = PaperModel();
  const int nq = m.nq();
  Eigen::MatrixXd B = Eigen::MatrixXd::Identity(nq, nq);
  for (int i = 0; i + 1 < nq; ++i) B(i, i + 1) = 0.3;
  m.damping = B * m.damping * B.transpose();  // SPD, not diagonal
  Algorithm1Options o = TestOptions();
  o.inputs.input = GpInput::kQU;
  for (int i = 0; i < nq; ++i) o.q_noise_sd.push_back(1e-4 * (1 + i));
  const double gamma0 = 2.0;
  Algorithm1Trainer trainer(m, gamma0, o);
  const learning::GpOptions& g = trainer.gp()->options();
  const Eigen::Map<const Eigen::VectorXd> sd(o.q_noise_sd.data(), nq);
  const Eigen::MatrixXd S = gamma0 * gamma0 * m.damping * sd.array().square().matrix().asDiagonal() * m.damping.transpose();
  ASSERT_EQ(static_cast<int>(g.min_noise_variances.size()), nq);
  for (int j = 0; j < nq; ++j) EXPECT_DOUBLE_EQ(g.min_noise_variances[j], S(j, j)) << j;
  ASSERT_EQ(static_cast<int>(g.fit.min_length_scales.size()), nq + m.nu());
  for (int i = 0; i < nq; ++i) EXPECT_DOUBLE_EQ(g.fit.min_length_scales[i], 3.0 * sd[i]) << i;
  for (int i = nq; i < nq + m.nu(); ++i) EXPECT_EQ(g.fit.min_length_scales[i], 0.0) << i;  // u: no floor
}

// EstimateWhiteNoiseSd: white noise of known sd on a slow ramp with a step (a hold program):
// within 5 % over 20000 samples (the MAD's relative sd ~ 1.1 / sqrt(N) ~ 1 %).
TEST(Algorithm1, WhiteNoiseSdOfALogIsItsMeasurementNoise) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::MatrixXd x(20000, 2);
  for (int k = 0; k < x.rows(); ++k) {
    const double motion = 1e-6 * k + (k > 10000 ? 0.01 : 0.0);
    x(k, 0) = motion + 2e-4 * n01(rng);
    x(k, 1) = motion + 5e-5 * n01(rng);
  }
  const std::vector<double> sd = EstimateWhiteNoiseSd(x);
  EXPECT_NEAR(sd[0], 2e-4, 0.05 * 2e-4);
  EXPECT_NEAR(sd[1], 5e-5, 0.05 * 5e-5);
}

TEST(Algorithm1, TrainedGpReducesTheBiasAtTheTrainingStates) {
  const Model m = PaperModel();
  const std::vector<Eigen::VectorXd> holds = FourHolds();
  const HoldLog log = RunHolds(holds, 10.0);
  Algorithm1Options o = TestOptions();
  o.max_appends_per_hold = 3;
  Algorithm1Trainer trainer(m, 10.0, o);
  RunAlgorithm1(&trainer, log.t, log.q, log.u);
  EXPECT_GE(trainer.samples().size(), 6u);
  EXPECT_LE(trainer.samples().size(), 12u);
  ASSERT_TRUE(trainer.Refit());
  // Run the trained observer over the same log outside the training phase.
  auto obs = MakeLearnedConstantGainObserver(
      m, 10.0, std::make_shared<GpCorrection>(trainer.gp(), m.nq(), m.nu(), o.inputs));
  const EstimateLog el = RunObserver(obs.get(), log.t, log.q, log.u);
  for (int k = 0; k < 4; ++k) {
    // Nominal observer: tau_hat -> Psi(q) (the bias, here 0.05 - 0.09 N); learned:
    // Psi(q) - Psi_hat(q) at the hold's end, a training state up to the motion after its
    // last sample. What is left: (a) the targets are Psi at the sample states up to the
    // observer's lag there, |dPsi/dq| |q'| / gamma <= 0.55 N/m x 1e-4 m/s / 10 1/s =
    // 5.5e-6 N (qhat' under the steady-state threshold); (b) the GP reproduces its targets
    // up to its fitted noise (measured < 4e-8 N); (c) after the last sample q still moves by
    // <= |q'| / lambda = 1e-4 / 1.4 = 7e-5 m (the slowest mode, 1.4 1/s), changing
    // Psi - Psi_hat by <= (0.55 + |dPsi_hat/dq|) 7e-5 N, ~1e-4 N for a GP slope ~1 N/m.
    // Measured: 6e-8 N (holds with a sample near their end) to 7e-6 N.
    const Eigen::Index row = (k + 1) * 1000 - 1;
    Eigen::VectorXd psi;
    TruePsi(log.q.row(row).transpose(), &psi);
    EXPECT_GT(psi.norm(), 0.04) << "hold " << k;
    EXPECT_LT(el.tau_hat.row(row).norm(), 1.5e-4) << "hold " << k;
  }
}

// Confidence gating (learned_observer.h). A GP with known hyperparameters (sigma_f^2 =
// 0.04, length scales l = 2 mm, zero mean) on 4 training inputs near `center`, 1-4 mm apart
// (X_k = center + 1e-3 (k .. k + 1 spread over the coordinates)).
struct GatedGp {
  std::shared_ptr<learning::MultiOutputGp> gp;
  Eigen::VectorXd center;
  double l = 2e-3;
};

GatedGp MakeGatedGp(const Eigen::VectorXd& center, int outputs) {
  GatedGp g;
  g.center = center;
  const int p = static_cast<int>(center.size());
  Eigen::MatrixXd X(4, p), Y(4, outputs);
  for (int k = 0; k < 4; ++k) {
    X.row(k) = center.transpose() + 1e-3 * Eigen::RowVectorXd::LinSpaced(p, k, k + 1);
    for (int j = 0; j < outputs; ++j) Y(k, j) = 0.1 + 0.01 * k + 0.001 * j;
  }
  learning::Hyperparameters h;
  h.log_signal_variance = std::log(0.04);
  h.log_length_scales = Eigen::VectorXd::Constant(p, std::log(g.l));
  h.log_noise_variance = std::log(1e-8);
  learning::GpOptions o;
  o.mean = learning::MeanType::kZero;
  g.gp = std::make_shared<learning::MultiOutputGp>(o);
  g.gp->Compute(X, Y, std::vector<learning::Hyperparameters>(outputs, h));
  return g;
}

// 2.5 length scales from the nearest training input in coordinate 0 (d^2 ~ 7 l^2 in all):
// certainty ~ exp(-d^2 / l^2) ~ 1e-3 < gate_lower = 0.05, yet the ungated mean
// ~ exp(-d^2 / 2 l^2) 0.1 ~ 3e-3 is not 0 (the kernel has not underflowed), so a zero
// there is the gate's, not round-off's.
Eigen::VectorXd FarPoint(const GatedGp& g) {
  Eigen::VectorXd x = g.center;
  x[0] -= 2.5 * g.l;
  return x;
}

TEST(GpGating, FarFromTheDataTheCorrectionIsExactlyZeroAndTheObserverTheNominalOne) {
  const Model m = PaperModel();
  const int nq = m.nq(), nu = m.nu();
  GpInputOptions off;
  off.gate = false;
  {  // Input q, at one posture.
    const GatedGp g = MakeGatedGp(Eigen::VectorXd::Constant(nq, 0.02), nq);
    GpCorrection gated(g.gp, nq, nu), ungated(g.gp, nq, nu, off);
    const Eigen::VectorXd q = FarPoint(g), u = Eigen::VectorXd::Zero(nu);
    Eigen::VectorXd psi_gated, psi_raw, mean, var, raw_var;
    gated.Calc(q, u, &psi_gated);
    ungated.Calc(q, u, &psi_raw);
    EXPECT_GT(psi_raw.cwiseAbs().minCoeff(), 1e-4);
    EXPECT_EQ(psi_gated, Eigen::VectorXd::Zero(nq));
    // The variance reported for the covariance is the GP's own, gated or not.
    gated.CalcWithVariance(q, u, &mean, &var);
    ungated.CalcWithVariance(q, u, &psi_raw, &raw_var);
    EXPECT_EQ(mean, Eigen::VectorXd::Zero(nq));
    EXPECT_EQ(var, raw_var);
    for (int j = 0; j < nq; ++j) EXPECT_GT(raw_var[j], 0.9 * 0.04) << j;  // nearly the prior: certainty < 0.1
  }
  // Input u (scale 1), a whole log under the constant input PaperInput(), which is the far
  // point of a GP trained 2.5 length scales away: the gated learned observer IS the nominal
  // eq. (11), bit for bit, and the ungated one is not (its tails still correct).
  Eigen::VectorXd c = PaperInput();
  c[0] += 2.5 * 2e-3;
  const GatedGp g = MakeGatedGp(c, nq);
  ASSERT_TRUE(FarPoint(g).isApprox(PaperInput()));
  GpInputOptions u_in;
  u_in.input = GpInput::kU;
  u_in.u_scale = 1.0;
  GpInputOptions u_off = u_in;
  u_off.gate = false;
  Plant13 plant{m, [](double) { return PaperInput(); }, [](double) { return Eigen::VectorXd::Zero(6); }};
  Eigen::VectorXd t;
  Eigen::MatrixXd Q, U;
  plant.Run(2.0, 1e-3, 10, &t, &Q, &U);
  auto learned = MakeLearnedConstantGainObserver(m, 5.0, std::make_shared<GpCorrection>(g.gp, nq, nu, u_in));
  auto nominal = MakeConstantGainObserver(m, 5.0);
  auto raw = MakeLearnedConstantGainObserver(m, 5.0, std::make_shared<GpCorrection>(g.gp, nq, nu, u_off));
  const EstimateLog b = RunObserver(nominal.get(), t, Q, U);
  EXPECT_EQ(RunObserver(learned.get(), t, Q, U).tau_hat, b.tau_hat);
  EXPECT_GT((RunObserver(raw.get(), t, Q, U).tau_hat - b.tau_hat).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(GpGating, AtTheDataTheFullMeanAndInBetweenInProportionToTheCertainty) {
  const Model m = PaperModel();
  const int nq = m.nq();
  const GatedGp g = MakeGatedGp(Eigen::VectorXd::Constant(nq, 0.02), nq);
  GpCorrection gated(g.gp, nq, m.nu());
  GpInputOptions off;
  off.gate = false;
  GpCorrection ungated(g.gp, nq, m.nu(), off);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(m.nu());
  Eigen::VectorXd psi_gated, psi_raw, var;
  // At a training input: certainty 1 - 1e-8 / 0.04 > gate_upper: the mean itself.
  const Eigen::VectorXd q0 = g.gp->exact_output(0).Inputs().row(1).transpose();
  gated.Calc(q0, u, &psi_gated);
  ungated.Calc(q0, u, &psi_raw);
  EXPECT_EQ(psi_gated, psi_raw);
  // Between: the gate is the ramp of the certainty, g = (c - 0.05) / (0.5 - 0.05).
  Eigen::VectorXd q = g.center;
  q[0] -= 1.1 * g.l;
  gated.Calc(q, u, &psi_gated);
  ungated.CalcWithVariance(q, u, &psi_raw, &var);
  int between = 0;
  for (int j = 0; j < nq; ++j) {
    const double c = 1.0 - var[j] / 0.04;
    const double expected = std::clamp((c - 0.05) / 0.45, 0.0, 1.0);
    EXPECT_NEAR(psi_gated[j], expected * psi_raw[j], 1e-12 * std::abs(psi_raw[j])) << j;
    between += expected > 0.0 && expected < 1.0;
  }
  EXPECT_EQ(between, nq);  // the point was chosen inside the ramp for every output
}

// Coverage in the GP's length scales through the observer's input map: with input u at
// u_scale 1e-3, a u of 2 length scales / 1e-3 from the nearest training input is at
// distance 2 (catches the distance taken on the unscaled u, or on q); an unconditioned GP
// covers nothing (+infinity, not 0).
TEST(GpCoverage, DistanceIsMeasuredOnTheScaledInputInLengthScales) {
  const Model m = PaperModel();
  const int nq = m.nq(), nu = m.nu();
  const GatedGp g = MakeGatedGp(Eigen::VectorXd::Constant(nu, 0.02), nq);
  GpInputOptions u_in;
  u_in.input = GpInput::kU;
  u_in.u_scale = 1e-3;
  GpCorrection c(g.gp, nq, nu, u_in);
  const Eigen::VectorXd x0 = g.gp->exact_output(0).Inputs().row(0).transpose();
  Eigen::VectorXd u = x0 / 1e-3;
  u[0] -= 2.0 * g.l / 1e-3;  // away from every training input, which lie at larger u[0]
  Eigen::VectorXd r;
  c.CalcCoverage(Eigen::VectorXd::Zero(nq), u, &r);
  ASSERT_EQ(r.size(), nq);
  for (int j = 0; j < nq; ++j) EXPECT_NEAR(r[j], 2.0, 1e-9) << j;
  c.CalcCoverage(Eigen::VectorXd::Zero(nq), x0 / 1e-3, &r);
  EXPECT_LT(r.maxCoeff(), 1e-9);
  GpCorrection empty(std::make_shared<learning::MultiOutputGp>(learning::GpOptions{}), nq, nu, u_in);
  empty.CalcCoverage(Eigen::VectorXd::Zero(nq), u, &r);
  EXPECT_TRUE(std::isinf(r.minCoeff()));
}

TEST(GpGating, InvalidGateOptionsAreRefused) {
  GpInputOptions o;
  std::string e;
  EXPECT_TRUE(o.IsValid(&e));
  o.gate_lower = 0.6;  // above gate_upper
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("gate_lower"), std::string::npos) << e;
  o.gate = false;  // ignored when off
  EXPECT_TRUE(o.IsValid(&e));
}

// gp.yaml's input record (issue 19): written as the inputs are, and a GP trained on one
// input is refused for another.
TEST(GpInputRecord, RoundTripAndMismatchesAreRefusedNamingTheField) {
  GpInputOptions u_in;
  u_in.input = GpInput::kU;
  u_in.u_scale = 2.5e-5;
  const learning::GpInputRecord r = MakeGpInputRecord(u_in, 3, 2);
  EXPECT_EQ(r.kind, "u");
  EXPECT_EQ(r.scale, (std::vector<double>{2.5e-5, 2.5e-5}));
  GpInputOptions got;  // defaults (q, 1e-5), nothing given: the file's values win
  ApplyGpInputRecord(r, "gp.yaml", 3, 2, false, false, &got);
  EXPECT_EQ(got.input, GpInput::kU);
  EXPECT_EQ(got.u_scale, 2.5e-5);
  GpInputOptions q_given;  // --gp_input=q given explicitly
  try {
    ApplyGpInputRecord(r, "gp.yaml", 3, 2, true, false, &q_given);
    ADD_FAILURE() << "a q input accepted for a GP trained on u";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gp.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("input.kind"), std::string::npos) << e.what();
  }
  auto field_of = [&](int nu, bool kind_given, bool scale_given, GpInputOptions o) -> std::string {
    try {
      ApplyGpInputRecord(r, "gp.yaml", 3, nu, kind_given, scale_given, &o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  GpInputOptions scale_given;
  scale_given.input = GpInput::kU;
  scale_given.u_scale = 1e-5;
  const std::string scale_error = field_of(2, true, true, scale_given);
  EXPECT_NE(scale_error.find("input.scale"), std::string::npos) << scale_error;
  EXPECT_NE(scale_error.find("--gp_u_scale=1e-05"), std::string::npos) << scale_error;
  // A record for another input dimension (2 u scales, the model has nu = 3).
  const std::string dim_error = field_of(3, false, false, GpInputOptions{});
  EXPECT_NE(dim_error.find("input_dim"), std::string::npos) << dim_error;
  EXPECT_NE(dim_error.find("saved for input dimension 2, expected 3"), std::string::npos) << dim_error;
  // No record: the options stay.
  GpInputOptions keep;
  ApplyGpInputRecord(learning::GpInputRecord{}, "gp.yaml", 3, 2, false, false, &keep);
  EXPECT_EQ(keep.input, GpInput::kQ);
}

TEST(Theorem3, VarianceOfTauHatIsGammaSigmaSquaredOverTwo) {
  // White noise W of intensity sigma^2 in model (13) (Euler-Maruyama, h = 2e-3 s, every
  // step sampled), the learned observer with Psi_hat = Psi: tau_hat' = gamma (W - tau_hat),
  // an Ornstein-Uhlenbeck process with stationary variance gamma sigma^2 / 2 (to 1e-4 for
  // the exact first-order-hold step at gamma h = 0.02; estimation/theorem3_monte_carlo.h,
  // which the theorem3.variance_ratio claim runs too).
  const Model m = PaperModel();
  Theorem3Options o;
  o.sigma = 0.1;
  o.gamma = 10.0;
  o.step = 2e-3;
  o.duration = 1000.0;
  o.skip = 2.0;  // 20 time constants
  o.seed = 42;
  const Theorem3Result r = RunTheorem3MonteCarlo(m, PaperInput(), TruePsi, o);
  ASSERT_EQ(r.rejected, 0);
  const double expected = o.gamma * o.sigma * o.sigma / 2.0;
  EXPECT_DOUBLE_EQ(r.expected, expected);
  // Sampling error: ~sqrt(2 / (gamma T)) / sqrt(6) ~ 0.6 % per mean of the six outputs.
  EXPECT_NEAR(r.ratio, 1.0, 0.03) << "variances " << r.variance.transpose();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.variance[i] / expected, 1.0, 0.06) << "output " << i;
  // The mean error is bounded by the GP's error, here zero: |mean| ~ sqrt(var / (gamma T)).
  EXPECT_LT(r.mean.cwiseAbs().maxCoeff(),
            5.0 * std::sqrt(expected / (o.gamma * o.duration)) * 3.0);
}

}  // namespace
}  // namespace softdob
