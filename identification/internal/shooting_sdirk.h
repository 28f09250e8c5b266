#ifndef SOFTDOB_IDENTIFICATION_INTERNAL_SHOOTING_SDIRK_H_
#define SOFTDOB_IDENTIFICATION_INTERNAL_SHOOTING_SDIRK_H_
// The L-stable implicit integrator of a shooting interval, with the exact forward
// sensitivities of its discrete map; FullShootingResidual (shooting_full.cc) uses it where
// it is cheaper than RK4 (shooting_rk4.h; the rule: ChooseIntegrator, identify.cc, and
// IdentificationOptions::integrator, identify.h). Internal to identification/.
//
// The method: Alexander's 2-stage SDIRK (R. Alexander, SIAM J. Numer. Anal. 14 (1977)),
//     gamma | gamma      0           gamma = 1 - 1/sqrt(2)
//         1 | 1 - gamma  gamma
//     ------+-----------------
//           | 1 - gamma  gamma
// order 2, L-stable (stability function R(z) = (1 + (1 - 2 gamma) z) / (1 - gamma z)^2:
// |R| <= 1 on the left half-plane and R(-inf) = 0) and stiffly accurate (x_{n+1} is the
// last stage), so a mode with h lambda = -1e4 is damped to |R| ~ 5e-4 in one step where
// RK4 multiplies it by ~4e14. Why this one and not a Rosenbrock-W method: the stage
// equations are solved to convergence, so the residual is the exact discrete map whatever
// Jacobian the Newton iteration uses, and the sensitivities below are its exact
// derivative; a Rosenbrock-W method's map depends on the Jacobian it is given, so holding
// the Jacobian over several samples (sensitivity_refresh) would change the residual
// itself, not only its derivative. Its cost: two implicit stages per step with one LU of
// the 2 nq x 2 nq iteration matrix M = I - h gamma J, shared by both stages.
//
// In the Z form (Z_i = X_i - x_n) a step of x' = f(x, p) with u held is
//     Z1 = h gamma f(x_n + Z1)
//     Z2 = ((1 - gamma) / gamma) Z1 + h gamma f(x_n + Z2),    x_{n+1} = x_n + Z2,
// each solved by Newton's method with M (simplified Newton: M from the Jacobian at the
// previous converged stage, or held over sensitivity_refresh samples), to
// |dZ_i| <= kNewtonTolerance (|x_n,i| + |Z_i|) + kNewtonFloor max_j |x_n,j|.
// Differentiating the converged stage equations in P = dx/d(s, p) (the initial state and
// the parameters; f_p the rate's direct parameter derivative, zero in the state columns):
//     (I - h gamma f_x(X1)) S1 = P_n + h gamma f_p(X1)
//     (I - h gamma f_x(X2)) S2 = P_n + ((1 - gamma) / gamma) (S1 - P_n) + h gamma f_p(X2)
//     P_{n+1} = S2
// (the second from dK1 = (S1 - P_n) / (h gamma), stage 1's own equation). With
// data.refresh == 0 f_x is re-evaluated at every converged stage and these are the exact
// derivatives of the discrete map (to the Newton tolerance). With refresh = N >= 1 the
// costly parts of f_x (RateJacobianParts, residuals.h) are evaluated at the first stage of
// every N-th sample interval and held, and f_x is re-assembled from them at every
// converged stage (reassemble(f, &fx): the stage's own acceleration, input and B^-1;
// M refactored), also for the residuals alone, so that Newton takes the same path either
// way. The residuals stay exact (Newton converges to the same stages with any nonsingular
// M), the Jacobian is off by the parts' change over N samples. Holding f_x itself, as RK4
// does, is off by ~|d f_x| / |f_x| in the stiff modes (S ~ -(h gamma f_x)^-1 (...) there),
// and after an input step f_x carries the step's transient acceleration: 6-81 % per column
// on the paper's arm, and 22 Gauss-Newton iterations instead of 5 (docs/identification.md).
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "identification/internal/residuals.h"

namespace softdob::internal {

constexpr double kSdirkGamma = 0.29289321881345247560;  // 1 - 1/sqrt(2)
// Newton: relative tolerance on the stage increment (far below the method's truncation
// error, ~0.04 (h lambda)^3 relative per step, and below the 1e-6-relative central
// differences the sensitivity test uses), an absolute floor relative to the state's size
// for a stage at rest, the iterations before the Jacobian is refreshed and the refreshes
// before the stage is declared failed (a diverging trial step).
constexpr double kNewtonTolerance = 1e-11;
constexpr double kNewtonFloor = 1e-14;
constexpr int kMaxNewtonIterations = 8;
constexpr int kMaxNewtonRefreshes = 3;

// The iteration matrix M = I - h gamma J and its LU, for the J it was built from.
struct SdirkMatrix {
  Eigen::MatrixXd J;
  double h = -1;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  void Factor(double h_in) {
    h = h_in;
    lu.compute(Eigen::MatrixXd::Identity(J.rows(), J.cols()) - (h * kSdirkGamma) * J);
  }
};

// Whether every |dz_i| is within `factor` times the Newton tolerance (see above).
inline bool NewtonConverged(const Eigen::VectorXd& dz, const Eigen::VectorXd& z,
                            const Eigen::VectorXd& x, double factor = 1.0) {
  const double floor = kNewtonFloor * x.cwiseAbs().maxCoeff();
  for (int i = 0; i < dz.size(); ++i) {
    if (std::abs(dz[i]) > factor * (kNewtonTolerance * (std::abs(x[i]) + std::abs(z[i])) + floor)) {
      return false;
    }
  }
  return true;
}
// A stalled iteration within this factor of the tolerance has reached round-off (a
// velocity at rest, computed from forces that cancel to 1e-3 of their size, is not
// resolved to 1e-11 of itself) and is accepted; further out it refreshes the Jacobian.
constexpr double kNewtonRoundOffFactor = 1e3;
// The largest contraction rate at which a stage is accepted on its predicted error.
constexpr double kMaxEarlyStopContraction = 0.1;

// Solves z = e + h gamma f(x + z) for z (in: the initial guess) with Newton's method on
// *m, refreshing m's Jacobian at the current iterate (at most kMaxNewtonRefreshes times)
// when the iteration stalls: |dz| shrinks by less than half, or kMaxNewtonIterations
// iterations since the last refresh (a Jacobian from far away, e.g. from before the fast
// transient that follows an input step, converges linearly and slowly). rate(xs, jac, &f,
// fx) as in IntegrateShootingIntervalSdirk. On return *f = f(x + z) at the last iterate,
// and *refreshed (may be null) the number of Jacobian refreshes. False when a rate
// evaluation failed or Newton did not converge.
template <typename Rate>
bool SolveSdirkStage(const Eigen::VectorXd& x, const Eigen::VectorXd& e, double h,
                     const Rate& rate, SdirkMatrix* m, Eigen::VectorXd* z, Eigen::VectorXd* f,
                     int* refreshed = nullptr) {
  int refreshes = 0;
  if (refreshed != nullptr) *refreshed = 0;
  double last = std::numeric_limits<double>::infinity();
  for (int since = 0; refreshes <= kMaxNewtonRefreshes; ++since) {
    if (!rate(x + *z, false, f, nullptr)) return false;
    // g(z) = z - e - h gamma f(x + z);  M dz = -g
    const Eigen::VectorXd dz = m->lu.solve(e + (h * kSdirkGamma) * *f - *z);
    if (!dz.allFinite()) return false;
    *z += dz;
    if (NewtonConverged(dz, *z, x)) return true;
    const double size = dz.cwiseAbs().maxCoeff();
    // Contracting at the rate theta (measured on the last two increments, which over-
    // estimates a quadratic rate), z is within theta / (1 - theta) |dz| of the solution:
    // converged when that is within the tolerance, one rate evaluation sooner (Hairer and
    // Wanner, Solving ODEs II, IV.8). Only where theta is small (an iteration matrix close
    // to the stage's Jacobian), where two increments measure the rate reliably; a slow
    // linear contraction (a Jacobian held from far away) waits for the increment itself.
    if (since > 0 && size < kMaxEarlyStopContraction * last) {
      const double theta = size / last;
      if (NewtonConverged(dz, *z, x, (1 - theta) / theta)) return true;
    }
    const bool stalled = since >= kMaxNewtonIterations || (since > 0 && size > 0.5 * last);
    last = size;
    if (!stalled) continue;
    if (NewtonConverged(dz, *z, x, kNewtonRoundOffFactor)) return true;
    if (refreshes++ == kMaxNewtonRefreshes) break;
    if (refreshed != nullptr) ++*refreshed;
    Eigen::VectorXd f_unused;
    if (!rate(x + *z, true, &f_unused, &m->J)) return false;
    m->Factor(h);
    since = -1;
    last = std::numeric_limits<double>::infinity();
  }
  return false;
}

// M at a converged stage xs (f: the rate there): re-assembled from the held parts, or,
// when Newton refreshed the Jacobian during the stage (its parts then come from an
// iterate, possibly far from the trajectory), evaluated afresh at xs.
template <typename Rate, typename Reassemble>
bool Reassembled(const Eigen::VectorXd& xs, bool refreshed, const Rate& rate,
                 const Reassemble& reassemble, Eigen::VectorXd* f, double h, SdirkMatrix* m) {
  if (refreshed ? !rate(xs, true, f, &m->J) : !reassemble(*f, &m->J)) return false;
  m->Factor(h);
  return true;
}

// Integrates one shooting interval as IntegrateShootingInterval (shooting_rk4.h) does, with
// data.substeps SDIRK steps per sample interval: measure(m) at every sample m, u held over
// each interval, x and P = dx/d(s, p) advanced (P when want). rate(xs, jac, &f, fx) with u
// bound by set_input(u) evaluates f(xs) and, when jac, the state Jacobian into *fx (and
// holds its parts); reassemble(f, &fx) writes the state Jacobian from the held parts at the
// state of the last rate evaluation, whose rate was f; false from either stops the loop (a
// diverging trial step). direct(xs, &fp) writes the rate's direct
// parameter derivative at xs (same size as P, zero in the state columns). Returns false
// when a stage failed.
template <typename SetInput, typename Rate, typename Reassemble, typename Direct,
          typename Measure>
bool IntegrateShootingIntervalSdirk(const ShootingData& data, bool want, Eigen::VectorXd* x,
                                    Eigen::MatrixXd* P, const SetInput& set_input,
                                    const Rate& rate, const Reassemble& reassemble,
                                    const Direct& direct, const Measure& measure) {
  constexpr double g = kSdirkGamma;
  const bool exact = data.refresh == 0;
  const int length = data.length();
  SdirkMatrix m;
  Eigen::VectorXd f, z1, z2, e;
  Eigen::MatrixXd fp, s1, rhs;
  for (int k = 0; k < length; ++k) {
    measure(k);
    if (k == length - 1 && !data.has_next) break;
    set_input(data.u.row(k).transpose());
    const double h = (data.t[k + 1] - data.t[k]) / data.substeps;
    for (int s = 0; s < data.substeps; ++s) {
      // The Jacobian: fresh at the interval's start (exact mode: only the first; every
      // refresh-th interval otherwise), and f(x_n) for the first stage's guess.
      if ((k == 0 && s == 0) || (!exact && s == 0 && k % data.refresh == 0)) {
        if (!rate(*x, true, &f, &m.J)) return false;
        m.Factor(h);
      } else if (m.h != h) {
        m.Factor(h);  // a new sample interval of another length: same J
      }
      // Stage 1, from the explicit guess Z1 = h gamma f(x_n).
      z1 = (h * g) * f;
      int refreshed = 0;
      if (!SolveSdirkStage(*x, Eigen::VectorXd::Zero(x->size()), h, rate, &m, &z1, &f,
                           &refreshed)) {
        return false;
      }
      // M at the converged stage: from the held parts (exact: only for the residuals; the
      // sensitivities below evaluate the Jacobian there).
      if ((!exact || !want) &&
          !Reassembled(*x + z1, refreshed > 0, rate, reassemble, &f, h, &m)) {
        return false;
      }
      if (want) {
        if (exact && !rate(*x + z1, true, &f, &m.J)) return false;
        if (exact) m.Factor(h);
        direct(*x + z1, &fp);
        s1 = m.lu.solve(*P + (h * g) * fp);
      }
      // Stage 2, from the guess Z2 = Z1 / gamma (both ~ h gamma f and h f).
      e = ((1 - g) / g) * z1;
      z2 = z1 / g;
      if (!SolveSdirkStage(*x, e, h, rate, &m, &z2, &f, &refreshed)) return false;
      // M at the converged stage: from the held parts (exact: only for the residuals; the
      // sensitivities below evaluate the Jacobian there).
      if ((!exact || !want) &&
          !Reassembled(*x + z2, refreshed > 0, rate, reassemble, &f, h, &m)) {
        return false;
      }
      if (want) {
        if (exact && !rate(*x + z2, true, &f, &m.J)) return false;
        if (exact) m.Factor(h);
        direct(*x + z2, &fp);
        rhs = *P + ((1 - g) / g) * (s1 - *P) + (h * g) * fp;  // not aliased with *P
        *P = m.lu.solve(rhs);
      }
      *x += z2;
      // f = f(x_{n+1}) to the Newton tolerance: the next step's first guess.
      f = (z2 - e) / (h * g);
    }
  }
  return true;
}

}  // namespace softdob::internal

#endif  // SOFTDOB_IDENTIFICATION_INTERNAL_SHOOTING_SDIRK_H_
