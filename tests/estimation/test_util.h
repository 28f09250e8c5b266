#ifndef SOFTDOB_TESTS_ESTIMATION_TEST_UTIL_H_
#define SOFTDOB_TESTS_ESTIMATION_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "estimation/disturbance_observer.h"
#include "estimation/quasi_static_plant.h"
#include "problems/dynamics.h"
#include "problems/robot_model.h"
#include "tests/test_matchers.h"  // MatricesNear

namespace softdob::testing {

// The paper's simulated robot (scenarios.h: 3 segments, L0 = 0.1 m, 0.1 kg, d = 0.1 m,
// K = D = 3 I, hanging), built here so the observer tests need only the dynamics.
inline Model PaperModel() {
  Model m;
  m.name = "paper_simulation";
  for (int i = 0; i < 3; ++i) m.segments.push_back({0.1, 0.1, 0.1, false});
  m.stiffness = 3.0 * Eigen::MatrixXd::Identity(6, 6);
  m.damping = 3.0 * Eigen::MatrixXd::Identity(6, 6);
  m.gravity = Eigen::Vector3d(0, 0, 9.81);
  ChooseQuadrature(&m);
  return m;
}

inline Eigen::VectorXd PaperInput() {
  Eigen::VectorXd u(6);
  u << 0.05, -0.05, 0.05, -0.05, 0.05, -0.05;
  return u;
}

inline Eigen::VectorXd PaperLoad() {
  Eigen::VectorXd tau(6);
  tau << -0.25, 0.25, -0.25, 0.25, -0.25, 0.25;
  return tau;
}

// Eq. (7) along a log: tau_hat(t) = e^{-int gamma} tau_hat(ts) + (1 - e^{-int gamma}) tau_ext,
// restarted at each change of tau_ext (piecewise constant loads), with int gamma the
// trapezoid of the observer's gamma samples. Returns max |tau_hat - closed form| over
// samples and components.
inline double MaxClosedFormError(const EstimateLog& est, const Eigen::MatrixXd& tau_ext) {
  const int n = static_cast<int>(est.t.size());
  Eigen::VectorXd start = est.tau_hat.row(0).transpose();
  Eigen::VectorXd load = tau_ext.row(0).transpose();
  double integral = 0.0, max_err = 0.0;
  for (int k = 1; k < n; ++k) {
    integral += 0.5 * (est.gamma[k] + est.gamma[k - 1]) * (est.t[k] - est.t[k - 1]);
    const double a = std::exp(-integral);
    const Eigen::VectorXd closed = a * start + (1.0 - a) * load;
    max_err = std::max(max_err, (est.tau_hat.row(k).transpose() - closed).cwiseAbs().maxCoeff());
    if ((tau_ext.row(k).transpose() - load).cwiseAbs().maxCoeff() > 0) {
      // Load step at t[k] (right-continuous loads): a new piece starts from tau_hat(t[k]).
      start = est.tau_hat.row(k).transpose();
      load = tau_ext.row(k).transpose();
      integral = 0.0;
    }
  }
  return max_err;
}

}  // namespace softdob::testing

#endif  // SOFTDOB_TESTS_ESTIMATION_TEST_UTIL_H_
