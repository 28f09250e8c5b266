// Links an installed softdob and evaluates the paper's simulated robot at q = 0.
#include <iostream>

#include "problems/dynamics.h"
#include "problems/scenarios.h"

int main() {
  const softdob::Model model = softdob::MakePaperSimulationModel();
  Eigen::MatrixXd B;
  softdob::CalcMassMatrix(model, Eigen::VectorXd::Zero(model.nq()).eval(), &B);
  std::cout << "downstream: softdob linked; B(0) is " << B.rows() << "x" << B.cols()
            << ", trace " << B.trace() << " kg\n";
  return B.rows() == model.nq() ? 0 : 1;
}
