// Links an installed softdob: the online Estimator (estimation/estimator.h) streaming a
// constant configuration-space load on the quasi-static model (2) at rest, as a user would
// stream motion capture, and the Cartesian force it maps at the tip.
#include <iostream>

#include "estimation/estimator.h"
#include "problems/dynamics.h"
#include "problems/scenarios.h"
#include "problems/statics.h"

int main() {
  const softdob::Model model = softdob::MakePaperSimulationModel();
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(model.nu());
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(model.nq(), 0.1);
  // The arm at rest under the load: q solves K q + G(q) = A u + tau.
  const softdob::StaticSolution rest = softdob::SolveStaticEquilibrium(model, u, tau);
  softdob::EstimatorOptions options;
  options.observer = softdob::ObserverKind::kConstant;
  options.gamma0 = 10.0;
  options.points = {{model.num_segments() - 1, 1.0}};  // the tip
  softdob::Estimator estimator(model, options);
  const softdob::EstimatorOutput* out = nullptr;
  for (int k = 0; k <= 500; ++k) out = &estimator.Update(0.01 * k, rest.q, u);  // 5 s, 100 Hz
  const double err = (out->estimate->tau_hat - tau).norm();
  std::cout << "downstream: softdob::estimation linked; |tau_hat - tau_ext| after 5 s = " << err
            << " N, tip force " << out->forces[0].force.transpose() << " N\n";
  return err < 1e-6 ? 0 : 1;
}
