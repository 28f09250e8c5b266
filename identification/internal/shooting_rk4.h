#ifndef SOFTDOB_IDENTIFICATION_INTERNAL_SHOOTING_RK4_H_
#define SOFTDOB_IDENTIFICATION_INTERNAL_SHOOTING_RK4_H_
// The RK4 loop with forward sensitivities that ShootingResidual (shooting.cc) and
// FullShootingResidual (shooting_full.cc) share; internal to identification/.
#include <Eigen/Core>

#include "identification/internal/residuals.h"

namespace softdob::internal {

// Integrates one shooting interval from x (state) and P = dx/dp (when want): at every
// sample m calls measure(m) (x and P are the state and sensitivity there), then, unless m
// is the last sample and no continuity follows, takes data.substeps classical RK4 steps
// of x' = k(x) with u held, and the same steps of P' = dk. stage(xs, dxs, u, jet, &k, &dk)
// evaluates the rate at xs and, when want, its sensitivity dk from dxs (the rate's state
// Jacobian re-evaluated when jet, held otherwise); false stops the loop (a diverging trial
// step). Returns false when a stage failed.
template <typename Stage, typename Measure>
bool IntegrateShootingInterval(const ShootingData& data, bool want, Eigen::VectorXd* x,
                               Eigen::MatrixXd* P, const Stage& stage, const Measure& measure) {
  Eigen::VectorXd k[4];
  Eigen::MatrixXd dk[4], Ps;
  const bool exact = data.refresh == 0;
  const int length = data.length();
  for (int m = 0; m < length; ++m) {
    measure(m);
    if (m == length - 1 && !data.has_next) break;
    const Eigen::VectorXd u = data.u.row(m).transpose();
    const double h = (data.t[m + 1] - data.t[m]) / data.substeps;
    const bool fresh = exact || m % data.refresh == 0;
    for (int s = 0; s < data.substeps; ++s) {
      if (!stage(*x, P, u, exact || (fresh && s == 0), &k[0], &dk[0])) return false;
      if (want) Ps = *P + (0.5 * h) * dk[0];
      if (!stage(*x + (0.5 * h) * k[0], &Ps, u, exact, &k[1], &dk[1])) return false;
      if (want) Ps = *P + (0.5 * h) * dk[1];
      if (!stage(*x + (0.5 * h) * k[1], &Ps, u, exact, &k[2], &dk[2])) return false;
      if (want) Ps = *P + h * dk[2];
      if (!stage(*x + h * k[2], &Ps, u, exact, &k[3], &dk[3])) return false;
      *x += (h / 6.0) * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
      if (want) *P += (h / 6.0) * (dk[0] + 2.0 * dk[1] + 2.0 * dk[2] + dk[3]);
    }
  }
  return true;
}

}  // namespace softdob::internal

#endif  // SOFTDOB_IDENTIFICATION_INTERNAL_SHOOTING_RK4_H_
