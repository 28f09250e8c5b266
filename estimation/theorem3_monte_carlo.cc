#include "estimation/theorem3_monte_carlo.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>
#include <random>

#include "estimation/learned_observer.h"
#include "problems/dynamics.h"

namespace softdob {
namespace {

// Model (13) by Euler-Maruyama: the sampled t, q and u of `steps` steps from q = 0.
void SimulateModel13(const Model& m, const Eigen::VectorXd& u, const Theorem3Psi& psi_fn,
                     const Theorem3Options& o, long steps, Eigen::VectorXd* t,
                     Eigen::MatrixXd* Q, Eigen::MatrixXd* U) {
  const int nq = m.nq();
  const double h = o.step;
  t->resize(steps + 1);
  Q->resize(steps + 1, nq);
  U->resize(steps + 1, m.nu());
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> N01(0.0, 1.0);
  const Eigen::LLT<Eigen::MatrixXd> D(m.damping);
  DynamicsWorkspace ws;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq), G, psi, xi(nq);
  Eigen::MatrixXd A;
  for (long k = 0; k <= steps; ++k) {
    (*t)[k] = k * h;
    Q->row(k) = q.transpose();
    U->row(k) = u.transpose();
    if (k == steps) break;
    CalcGravityForces(m, q, &ws, &G);
    CalcActuationMatrix(m, q, &ws, &A);
    psi_fn(q, &psi);
    for (int i = 0; i < nq; ++i) xi[i] = N01(rng);
    q += D.solve(h * (-m.stiffness * q - G + A * u + psi) + o.sigma * std::sqrt(h) * xi);
  }
}

}  // namespace

Theorem3Result RunTheorem3MonteCarlo(const Model& model, const Eigen::VectorXd& u,
                                     const Theorem3Psi& psi, const Theorem3Options& options) {
  CHECK_EQ(u.size(), model.nu()) << "Theorem 3: u size";
  CHECK(psi) << "Theorem 3: psi";
  CHECK(options.sigma >= 0 && options.gamma > 0 && options.step > 0 &&
        options.duration > options.skip && options.skip >= 0)
      << "Theorem 3: options";
  const long steps = std::lround(options.duration / options.step);
  Eigen::VectorXd t;
  Eigen::MatrixXd Q, U;
  SimulateModel13(model, u, psi, options, steps, &t, &Q, &U);

  auto observer = MakeLearnedConstantGainObserver(
      model, options.gamma,
      std::make_shared<FunctionCorrection>(
          model.nq(), model.nu(),
          [psi](const Eigen::VectorXd& q, const Eigen::VectorXd&, Eigen::VectorXd* p) {
            psi(q, p);
          }));
  const EstimateLog e = RunObserver(observer.get(), t, Q, U);

  const Eigen::Index skip = static_cast<Eigen::Index>(options.skip / options.step);
  const Eigen::MatrixXd tail = e.tau_hat.bottomRows(t.size() - skip);
  const Eigen::RowVectorXd mean = tail.colwise().mean();
  const Eigen::RowVectorXd variance = (tail.rowwise() - mean).array().square().colwise().mean();
  Theorem3Result r;
  r.mean = mean.transpose();
  r.variance = variance.transpose();
  r.expected = options.gamma * options.sigma * options.sigma / 2.0;
  r.ratio = variance.mean() / r.expected;
  r.samples = tail.rows();
  r.rejected = e.rejected;
  return r;
}

}  // namespace softdob
