#ifndef SOFTDOB_ESTIMATION_THEOREM3_MONTE_CARLO_H_
#define SOFTDOB_ESTIMATION_THEOREM3_MONTE_CARLO_H_

// Theorem 3 by simulation: the stationary variance of the learned observer's estimate under
// white process noise, gamma sigma^2 / 2 per output.
//
// Model (13), D q' = -K q - G(q) + A(q) u + Psi(q) + W with W white of intensity sigma^2
// (no external load), is integrated by Euler-Maruyama at step h from q = 0 with u held
// constant, q += D^-1 (h f(q) + sigma sqrt(h) xi), xi ~ N(0, I) from std::mt19937_64(seed),
// every step sampled. The learned constant-gain observer (eq. 14) with Psi_hat = Psi then
// obeys tau_hat' = gamma (W - tau_hat), an Ornstein-Uhlenbeck process with stationary
// variance gamma sigma^2 / 2. Its exact first-order-hold step gives, per component,
//   Var = gamma^2 phi1(x)^2 sigma^2 h / (1 - e^{-2x}),  x = gamma h,
// = gamma sigma^2 / 2 (1 + O(x^2)): 1.0000 at x = 0.02 (to 1e-4). Used by the Theorem 3
// test (tests/estimation/learned_observer_test.cc) and the theorem3.variance_ratio claim
// (benchmarks/reproduce/claims_twin.cc).

#include <Eigen/Core>
#include <cstdint>
#include <functional>

#include "problems/robot_model.h"

namespace softdob {

struct Theorem3Options {
  double sigma = 0.1;        // noise intensity sigma [N s^(1/2)]
  double gamma = 10.0;       // observer gain [1/s]
  double step = 2e-3;        // Euler-Maruyama step h = the sample period [s]
  double duration = 1000.0;  // [s]
  double skip = 2.0;         // [s] discarded before the statistics (20 / gamma at gamma = 10)
  uint64_t seed = 42;
};

struct Theorem3Result {
  Eigen::VectorXd variance;  // nq: each output's empirical variance after `skip` [N^2]
  Eigen::VectorXd mean;      // nq: each output's mean after `skip` [N]
  double expected = 0.0;     // gamma sigma^2 / 2 [N^2]
  double ratio = 0.0;        // mean of `variance` over the outputs / expected
  int64_t samples = 0;       // samples in the statistics
  int64_t rejected = 0;      // observer updates rejected (EstimateLog::rejected)
};

// psi(q, &psi) writes Psi(q) (nq values, [N]); it is both the plant's unmodelled term and
// the observer's Psi_hat. u: nu constant inputs. CHECKs the sizes and options.
using Theorem3Psi = std::function<void(const Eigen::VectorXd& q, Eigen::VectorXd* psi)>;
Theorem3Result RunTheorem3MonteCarlo(const Model& model, const Eigen::VectorXd& u,
                                     const Theorem3Psi& psi, const Theorem3Options& options);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_THEOREM3_MONTE_CARLO_H_
