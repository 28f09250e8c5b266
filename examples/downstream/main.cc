// Links an installed softdob::estimation: the online observer loop of eq. (11) on a
// constant configuration-space load, fed by the quasi-static model (2) at rest.
#include <iostream>

#include "estimation/disturbance_observer.h"
#include "problems/dynamics.h"
#include "problems/scenarios.h"
#include "problems/statics.h"

int main() {
  const softdob::Model model = softdob::MakePaperSimulationModel();
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(model.nu());
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(model.nq(), 0.1);
  // The arm at rest under the load: q solves K q + G(q) = A u + tau.
  const softdob::StaticSolution rest = softdob::SolveStaticEquilibrium(model, u, tau);
  auto observer = softdob::MakeConstantGainObserver(model, 10.0);
  observer->Reset(0.0, rest.q, u);
  for (int k = 1; k <= 500; ++k) observer->Update(0.01 * k, rest.q, u);  // 5 s at 100 Hz
  const double err = (observer->estimate().tau_hat - tau).norm();
  std::cout << "downstream: softdob::estimation linked; |tau_hat - tau_ext| after 5 s = " << err
            << " N\n";
  return err < 1e-6 ? 0 : 1;
}
