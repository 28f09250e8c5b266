// The generalised-momentum observer (estimation/momentum_observer.h) on the full
// dynamics (1), simulated by problems/simulator on the paper's robot.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>

#include "estimation/disturbance_observer.h"
#include "estimation/momentum_observer.h"
#include "problems/dynamics.h"
#include "problems/errors.h"
#include "problems/scenarios.h"
#include "problems/simulator.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// Counting operator new (this binary only), for the allocation-free check.
void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace softdob {
namespace {

constexpr double kGamma = 10.0;  // [1/s], the paper's gain

struct ObserverRun {
  Eigen::MatrixXd tau_hat;  // N x nq
  Eigen::MatrixXd beta;     // N x nq
};

// The observer over a log: the TRUE q, qd (true_velocity) or q only (FilteredDerivative).
ObserverRun RunMomentum(const SimulationLog& log, const Model& model, bool true_velocity,
                const MomentumObserverOptions& options = {}) {
  MomentumObserver obs(model, kGamma, options);
  const int n = static_cast<int>(log.t.size());
  ObserverRun run;
  run.tau_hat.resize(n, model.nq());
  run.beta.resize(n, model.nq());
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q = log.q.row(k).transpose();
    const Eigen::VectorXd qd = log.qd.row(k).transpose();
    const Eigen::VectorXd u = log.u.row(k).transpose();
    UpdateStatus s;
    if (k == 0) {
      s = true_velocity ? obs.Reset(log.t[k], q, qd, u) : obs.Reset(log.t[k], q, u);
    } else {
      s = true_velocity ? obs.Update(log.t[k], q, qd, u) : obs.Update(log.t[k], q, u);
    }
    EXPECT_EQ(s, UpdateStatus::kOk) << "sample " << k;
    run.tau_hat.row(k) = obs.tau_hat().transpose();
    run.beta.row(k) = obs.beta().transpose();
  }
  return run;
}

// The first-order closed form, restarted at each change of the (piecewise-constant)
// tau_ext of the log: ref(t) = tau + (est(ts) - tau) exp(-gamma (t - ts)).
Eigen::MatrixXd ClosedForm(const SimulationLog& log, const Eigen::MatrixXd& est) {
  const int n = static_cast<int>(log.t.size());
  Eigen::MatrixXd ref(n, est.cols());
  int ks = 0;
  for (int k = 0; k < n; ++k) {
    // The simulator logs tau_ext(t_k) with the step at t_contact = t_k itself
    // (t >= t_contact): the interval (t_k, t_{k+1}] carries row k's load, so the closed
    // form restarts at k when row k differs from row k-1.
    if (k > 0 && (log.tau_ext.row(k) - log.tau_ext.row(k - 1)).norm() > 0) ks = k;
    const Eigen::RowVectorXd tau = log.tau_ext.row(k);
    ref.row(k) = tau + (est.row(ks) - tau) * std::exp(-kGamma * (log.t[k] - log.t[ks]));
  }
  return ref;
}

// The tolerance of the closed form along a log, from the trapezoid rule and the sample
// interval (momentum_observer.h): r_k - r_{k-1} = gamma [dt (tau - (r_{k-1} + r_k)/2) + e_k],
// so the deviation from the Tustin recursion obeys E_k = rho E_{k-1} + gamma/(1 + x/2) |e_k|,
// rho = (1 - x/2)/(1 + x/2), x = gamma dt, with the local trapezoid error
//   |e_k| ~ dt^3/12 |beta''| ~ dt/12 |beta_{k+1} - 2 beta_k + beta_{k-1}|   (resolved motion),
//   |e_k| <= dt/2 |beta_k - beta_{k-1}|    in the step right after a jump of u or tau_ext
// (the stiff mode, ~4e3 1/s, is not resolved by dt: beta jumps within the step, and the
// trapezoid weights the old value by 1/2). Plus Tustin's phase error against exp:
// |rho^n - e^{-n x}| <= e^{-1} x^2/12 relative to |tau_hat(ts) - tau_ext|. The bound is
// 2 E_k (factor 2 for estimating beta'' from samples) + that term.
Eigen::VectorXd ClosedFormTolerance(const SimulationLog& log, const Eigen::MatrixXd& beta,
                                    const Eigen::MatrixXd& est) {
  const int n = static_cast<int>(log.t.size());
  Eigen::VectorXd tol(n);
  double e = 0.0, tustin = 0.0;
  tol[0] = 0.0;
  for (int k = 1; k < n; ++k) {
    const double dt = log.t[k] - log.t[k - 1];
    const double x = kGamma * dt;
    // Step k covers (t_{k-1}, t_k]; a load starting at t_{k-1} (row k-1 differs from row
    // k-2) or a jump of u (the u step at t = 0: k == 1) makes it a jump step.
    bool jump = k == 1 || (log.u.row(k) - log.u.row(k - 1)).norm() > 0;
    if (k >= 2 && (log.tau_ext.row(k - 1) - log.tau_ext.row(k - 2)).norm() > 0) jump = true;
    double local;
    if (jump) {
      local = 0.5 * dt * (beta.row(k) - beta.row(k - 1)).cwiseAbs().maxCoeff();
    } else {
      const int kp = std::min(k + 1, n - 1);
      local = dt / 12.0 *
              (beta.row(kp) - 2.0 * beta.row(k) + beta.row(k - 1)).cwiseAbs().maxCoeff();
    }
    e = (1.0 - x / 2) / (1.0 + x / 2) * e + kGamma / (1.0 + x / 2) * local;
    if ((log.tau_ext.row(k) - log.tau_ext.row(k - 1)).norm() > 0) {
      tustin = std::exp(-1.0) * x * x / 12.0 *
               (est.row(k) - log.tau_ext.row(k)).cwiseAbs().maxCoeff();
    }
    tol[k] = 2.0 * e + tustin + 1e-12;
  }
  return tol;
}

// 1. Closed form on model (1) with the true q, qd, u, during the fast transient of the
// paper's Simulation 1 (u step at 0 from rest: bending ~2 rad, lightly damped) with the
// load stepping at 0.3 s while the arm still swings (peak |qd| ~ 0.18 m/s). Sampled at
// 1 kHz (the bound is first order in dt at the jumps, see ClosedFormTolerance).
// Catches: a missing or wrong dynamic term in beta (mutation run: C^T qd dropped gives
// error 4.8e-3 N, 132x the bound at t = 1 s, and a final error above e^{-7} 0.25 N).
// Does NOT catch (bound too loose there, tried): r taken explicitly (r_{k-1} for r_k) in
// the trapezoid, whose effect at gamma dt = 0.01 is below the first-step error.
TEST(MomentumObserver, FollowsClosedFormDuringFastMotion) {
  Scenario sc = MakeSimulation1(Simulation1NominalLoad(), 0.3, 1.0);
  sc.options.sample_period = 1e-3;
  const SimulationLog log = Simulate(sc);
  ASSERT_TRUE(log.ok) << log.error;
  const Model model = MakePaperSimulationModel();
  const ObserverRun run = RunMomentum(log, model, true);
  const Eigen::MatrixXd ref = ClosedForm(log, run.tau_hat);
  const Eigen::VectorXd tol = ClosedFormTolerance(log, run.beta, run.tau_hat);
  double worst_ratio = 0.0, err = 0.0;
  int worst = 0;
  for (int k = 0; k < log.t.size(); ++k) {
    const double ek = (run.tau_hat.row(k) - ref.row(k)).cwiseAbs().maxCoeff();
    err = std::max(err, ek);
    if (ek / tol[k] > worst_ratio) {
      worst_ratio = ek / tol[k];
      worst = k;
    }
  }
  EXPECT_LE(worst_ratio, 1.0) << "at t = " << log.t[worst] << ": error "
                              << (run.tau_hat.row(worst) - ref.row(worst)).cwiseAbs().maxCoeff()
                              << " > bound " << tol[worst];
  // The load is actually tracked (not a vacuous closed form restarted from a wrong value).
  const int last = static_cast<int>(log.t.size()) - 1;
  EXPECT_LT((run.tau_hat.row(last) - log.tau_ext.row(last)).cwiseAbs().maxCoeff(),
            1.01 * std::exp(-kGamma * 0.7) * 0.25);

  // The quasi-static observer of eq. (11) on the same run, against the same closed form:
  // off by the dynamic forces B qdd + C qd.
  auto qs = MakeConstantGainObserver(model, kGamma);
  const EstimateLog qs_est = RunObserver(qs.get(), log.t, log.q, log.u);
  const Eigen::MatrixXd qs_ref = ClosedForm(log, qs_est.tau_hat);
  const double qs_err = (qs_est.tau_hat - qs_ref).cwiseAbs().maxCoeff();
  std::printf("closed form: momentum max err %.3e (max err/bound %.3f at t = %.3f, bound there "
              "%.3e, max bound %.3e); eq. 11 max err %.3e (ratio %.0f); peak |qd| %.3f m/s\n",
              err, worst_ratio, log.t[worst], tol[worst], tol.maxCoeff(), qs_err, qs_err / err,
              log.qd.cwiseAbs().maxCoeff());
  // Catches an observer that is itself quasi-static (e.g. p and C^T qd both dropped).
  EXPECT_GE(qs_err, 10.0 * err);
  // The arm does move fast here (otherwise the comparison says nothing).
  EXPECT_GT(log.qd.cwiseAbs().maxCoeff(), 0.1);
}

// 2. C^T qd = Bdot qd - C qd equals dT/dq, T = 1/2 qd^T B(q) qd, by central differences,
// at bent configurations with all coordinates moving. Catches a wrong Jet seeding (Bdot
// along q instead of qd), a transposed Bdot qd, or C qd added instead of subtracted.
TEST(MomentumObserver, CoriolisTransposeTermIsKineticEnergyGradient) {
  const Model model = MakePaperSimulationModel();
  MomentumObserver obs(model, kGamma);
  std::srand(3);
  double worst = 0.0;
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = 0.1 * Eigen::VectorXd::Random(model.nq());  // up to 1 rad/segment
    const Eigen::VectorXd qd = 0.5 * Eigen::VectorXd::Random(model.nq());
    Eigen::VectorXd ctqd;
    obs.CalcCoriolisTransposeTerm(q, qd, &ctqd);
    Eigen::VectorXd grad(model.nq());
    const double h = 1e-5;  // truncation ~h^2 |T_qqq| / 6, rounding ~1e-16 T / h
    for (int i = 0; i < model.nq(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      grad[i] = (CalcKineticEnergy(model, qp, qd) - CalcKineticEnergy(model, qm, qd)) / (2 * h);
    }
    const double rel = (ctqd - grad).norm() / grad.norm();
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-6) << "trial " << trial << "\nctqd " << ctqd.transpose() << "\ngrad "
                         << grad.transpose();
    // Not trivially satisfied: C^T qd differs from C qd here.
    EXPECT_GT((ctqd - CalcCoriolisForces(model, q, qd)).norm(), 1e-3 * grad.norm());
  }
  std::printf("C^T qd vs dT/dq: worst relative error %.2e\n", worst);
}

// FilteredDerivative alone: a ramp's slope is reproduced exactly in steady state and the
// low-passed q lags by 2 zeta / w; a sine at omega << w is delayed by ~2 zeta / w.
// Catches wrong step matrices (e.g. the g0/g1 split of the first-order hold swapped, a
// wrong sign in the augmented system).
TEST(FilteredDerivative, RampSlopeAndGroupDelay) {
  FilteredDerivativeOptions o;
  o.bandwidth = 50.0;
  FilteredDerivative f(1, o);
  const double dt = 0.01, slope = 0.3;
  f.Reset(0.0, Eigen::VectorXd::Zero(1));
  for (int k = 1; k <= 100; ++k) f.Update(k * dt, Eigen::VectorXd::Constant(1, slope * k * dt));
  EXPECT_NEAR(f.qd()[0], slope, 1e-9 * slope);  // 1 s = 50 / w: transient ~50 e^{-50}
  EXPECT_NEAR(1.0 * slope - f.y()[0], slope * o.GroupDelay(), 1e-9);
  // Sine at 2 rad/s: qd_f(t) ~ qd(t - 2 zeta / w) to O((omega / w)^2).
  const double om = 2.0;
  f.Reset(0.0, Eigen::VectorXd::Zero(1));
  double max_err = 0.0;
  for (int k = 1; k <= 400; ++k) {
    const double t = k * dt;
    f.Update(t, Eigen::VectorXd::Constant(1, std::sin(om * t)));
    if (t > 2.0) {
      max_err = std::max(max_err,
                         std::abs(f.qd()[0] - om * std::cos(om * (t - o.GroupDelay()))));
    }
  }
  // |H(j om)| = om / (1 + (om/w)^2) and the phase beyond the linear term are O((om/w)^2)
  // ~ 1.6e-3 relative; the first-order hold adds O((om dt)^2 / 12) = 3e-5.
  std::printf("filter: sine delay-model error %.2e (relative)\n", max_err / om);
  EXPECT_LT(max_err, 3e-3 * om);
}

// The hanging arm (u = 0, q = 0 is the equilibrium), a load step at 0.5 s, 100 Hz.
SimulationLog RestScenario(double noise, double duration) {
  Scenario sc = MakeSimulation1(Simulation1NominalLoad(), 0.5, duration);
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(sc.model.nu());
  sc.input = [u0](double) { return u0; };
  sc.options.sample_period = 0.01;
  sc.options.q_noise_std = noise;
  sc.options.seed = 7;
  return Simulate(sc);
}

// First time after ts the estimate (component 0) reaches 1 - e^-1 of the final load,
// interpolated linearly between samples, minus ts.
double RiseTime(const SimulationLog& log, const Eigen::MatrixXd& est, double ts) {
  const double target = (1.0 - std::exp(-1.0)) * log.tau_ext(log.t.size() - 1, 0);
  for (int k = 1; k < log.t.size(); ++k) {
    if (log.t[k] > ts && est(k, 0) / target >= 1.0) {
      const double a = (target - est(k - 1, 0)) / (est(k, 0) - est(k - 1, 0));
      return log.t[k - 1] + a * (log.t[k] - log.t[k - 1]) - ts;
    }
  }
  return std::numeric_limits<double>::infinity();
}

// Mean delay of the estimate after the load step (component 0): the area between the
// step and the response divided by the step, int_ts^T (1 - est/tau) dt.
double MeanDelay(const SimulationLog& log, const Eigen::MatrixXd& est, double ts) {
  const double tau = log.tau_ext(log.t.size() - 1, 0);
  double area = 0.0;
  for (int k = 1; k < log.t.size(); ++k) {
    if (log.t[k - 1] < ts - 1e-12) continue;
    area += 0.5 * (log.t[k] - log.t[k - 1]) * (2.0 - (est(k, 0) + est(k - 1, 0)) / tau);
  }
  return area;
}

// 3. q only (FilteredDerivative), 100 Hz, noise-free and with 1e-4 m noise (seeded): the
// hanging arm at rest, a 0.25 N load step at 0.5 s, 8 s. Bounds:
//  - at rest (the last second, 6.5 s after the step), noise-free: the slow creep (D/K ~
//    1 s) leaves velocities ~e^{-6.5} of the transient's, whose delayed terms are < 1e-4 N
//    (measured 3e-6 .. 1.3e-5 N);
//  - with noise sigma: qd_f noise sigma_v = sigma (w^3 dt / (4 zeta))^{1/2} enters r
//    directly as gamma B qd_f, so |err| < 4 gamma ||B||_F sigma_v (4 sigma; the K q and
//    D qd_f terms are low-passed by gamma and an order smaller);
//  - lag: the true-qd observer rises to 1 - e^-1 at 1/gamma (first order). With the
//    filter the 63 % rise is later, between 1/gamma + delta/2 and 1/gamma + delta,
//    delta = 2 zeta / w (measured ~0.65 delta: only the velocity terms B qd, D qd,
//    C^T qd are delayed, K q, G, A u are not); the mean delay (area between step and
//    response) stays 1/gamma (the delayed terms integrate to the same Delta q,
//    momentum_observer.h), within 2 %.
// Catches: the filter not used by Update(t, q, u) (rise = 1/gamma < lower bound), a
// filter with the wrong delay (e.g. zeta w instead of w: rise beyond the upper bound),
// a filter gain error (qd_f scaled: mean delay and rest error change), a noise
// amplification beyond the filter's (e.g. a raw finite difference: ~10x the bound).
TEST(MomentumObserver, FilteredVelocityConvergesAtRestAndLags) {
  const Model model = MakePaperSimulationModel();
  const double dt = 0.01;
  for (const double w : {25.0, 50.0, 100.0}) {
    for (const double noise : {0.0, 1e-4}) {
      if (noise > 0 && w != 50.0) continue;  // the noise case at the default bandwidth
      MomentumObserverOptions options;
      options.velocity_filter.bandwidth = w;
      const double delay = options.velocity_filter.GroupDelay();
      const SimulationLog log = RestScenario(noise, 8.0);
      ASSERT_TRUE(log.ok) << log.error;
      const ObserverRun run = RunMomentum(log, model, false, options);
      const ObserverRun exact = RunMomentum(log, model, true, options);  // true qd
      const int n = static_cast<int>(log.t.size());
      double err = 0.0;
      for (int k = n - 100; k < n; ++k) {
        err = std::max(err, (run.tau_hat.row(k) - log.tau_ext.row(k)).cwiseAbs().maxCoeff());
      }
      Eigen::MatrixXd B;
      CalcMassMatrix(model, Eigen::VectorXd(log.q_true.row(n - 1).transpose()), &B);
      const double sigma_v = noise * std::sqrt(w * w * w * dt / 4.0);
      const double bound = noise > 0 ? 4.0 * kGamma * B.norm() * sigma_v : 1e-4;
      const double rise = RiseTime(log, run.tau_hat, 0.5);
      const double rise_exact = RiseTime(log, exact.tau_hat, 0.5);
      const double mean = MeanDelay(log, run.tau_hat, 0.5);
      std::printf("q only, w %.0f rad/s, noise %.0e m: rest error %.3e N (bound %.3e, load "
                  "0.25 N); 63%% rise %.4f s (true qd %.4f s; 1/gamma + 2 zeta/w = %.4f s); "
                  "mean delay %.4f s (1/gamma = %.4f s)\n",
                  w, noise, err, bound, rise, rise_exact, 1.0 / kGamma + delay, mean,
                  1.0 / kGamma);
      EXPECT_LT(err, bound) << "w " << w << " noise " << noise;
      EXPECT_NEAR(rise_exact, 1.0 / kGamma, 2e-3);
      EXPECT_NEAR(mean, 1.0 / kGamma, 0.02 / kGamma);
      if (noise == 0.0) {
        EXPECT_GT(rise, 1.0 / kGamma + 0.5 * delay) << "w " << w;
        EXPECT_LT(rise, 1.0 / kGamma + delay) << "w " << w;
      }
    }
  }
}

// 4. Rejected samples hold the estimate; Update before Reset is rejected.
// Catches: a NaN sample advancing the integral (tau_hat becomes NaN), a repeated or
// earlier time accepted (a zero or negative step), Update before Reset using unset state.
TEST(MomentumObserver, RejectedSamplesHoldTheEstimate) {
  const Model model = MakePaperSimulationModel();
  MomentumObserver obs(model, kGamma);
  const Eigen::VectorXd q = 0.01 * Eigen::VectorXd::Ones(model.nq());
  const Eigen::VectorXd qd = 0.1 * Eigen::VectorXd::Ones(model.nq());
  const Eigen::VectorXd u = 0.05 * Eigen::VectorXd::Ones(model.nu());
  EXPECT_EQ(obs.Update(0.0, q, qd, u), UpdateStatus::kNotReset);
  EXPECT_EQ(obs.Update(0.0, q, u), UpdateStatus::kNotReset);
  EXPECT_FALSE(obs.is_reset());
  Eigen::VectorXd bad = q;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(obs.Reset(0.0, bad, qd, u), UpdateStatus::kNonFiniteSample);
  EXPECT_FALSE(obs.is_reset());
  ASSERT_EQ(obs.Reset(0.0, q, qd, u), UpdateStatus::kOk);
  ASSERT_EQ(obs.Update(0.01, q + 0.001 * qd, qd, u), UpdateStatus::kOk);
  const Eigen::VectorXd held = obs.tau_hat();
  ASSERT_GT(held.norm(), 0.0);  // the step did something (else "held" is vacuous)
  EXPECT_EQ(obs.Update(0.02, bad, qd, u), UpdateStatus::kNonFiniteSample);
  EXPECT_EQ(obs.Update(0.02, q, bad, u), UpdateStatus::kNonFiniteSample);
  EXPECT_EQ(obs.Update(0.02, bad, u), UpdateStatus::kNonFiniteSample);
  Eigen::VectorXd bad_u = u;
  bad_u[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(obs.Update(0.02, q, qd, bad_u), UpdateStatus::kNonFiniteSample);
  EXPECT_EQ(obs.Update(std::numeric_limits<double>::quiet_NaN(), q, qd, u),
            UpdateStatus::kNonFiniteSample);
  EXPECT_EQ(obs.Update(0.01, q, qd, u), UpdateStatus::kNonIncreasingTime);
  EXPECT_EQ(obs.Update(0.005, q, u), UpdateStatus::kNonIncreasingTime);
  EXPECT_EQ(obs.tau_hat(), held);
  EXPECT_EQ(obs.accepted_steps(), 1);
  // The next good sample continues from the held state exactly as without the rejects.
  MomentumObserver ref(model, kGamma);
  ref.Reset(0.0, q, qd, u);
  ref.Update(0.01, q + 0.001 * qd, qd, u);
  ref.Update(0.02, q, qd, u);
  ASSERT_EQ(obs.Update(0.02, q, qd, u), UpdateStatus::kOk);
  EXPECT_EQ(obs.tau_hat(), ref.tau_hat());
  // Invalid construction.
  EXPECT_THROW(MomentumObserver(model, 0.0), InputError);
  MomentumObserverOptions o;
  o.velocity_filter.bandwidth = -1.0;
  EXPECT_THROW(MomentumObserver(model, kGamma, o), InputError);
}

// Update allocates nothing after the first call (both overloads). Catches a temporary
// Eigen expression or a per-call CalcMassMatrix<Jet> (which allocates its scratch).
TEST(MomentumObserver, UpdateIsAllocationFree) {
  const Model model = MakePaperSimulationModel();
  MomentumObserver obs(model, kGamma);
  Eigen::VectorXd q = 0.01 * Eigen::VectorXd::Ones(model.nq());
  const Eigen::VectorXd qd = 0.1 * Eigen::VectorXd::Ones(model.nq());
  const Eigen::VectorXd u = 0.05 * Eigen::VectorXd::Ones(model.nu());
  obs.Reset(0.0, q, qd, u);
  obs.Update(0.01, q, qd, u);
  obs.Update(0.02, q, u);
  g_allocations = 0;
  g_counting = true;
  for (int k = 3; k < 20; ++k) {
    q[0] += 1e-4;
    obs.Update(0.01 * k, q, qd, u);
    obs.Update(0.01 * k + 0.005, q, u);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace softdob
