#ifndef SOFTDOB_TESTS_PROBLEMS_TEST_MODELS_H_
#define SOFTDOB_TESTS_PROBLEMS_TEST_MODELS_H_

#include <gtest/gtest.h>

#include <random>

#include "problems/dynamics.h"
#include "problems/robot_model.h"
#include "tests/test_matchers.h"  // MatricesNear

namespace softdob::testing {

// A model with n segments, non-uniform parameters, optionally every other segment with an
// elongation coordinate, quadrature chosen by the convergence test.
inline Model MakeTestModel(int n, bool elongation, InputModel input = InputModel::kPairedTorques) {
  Model m;
  m.name = "test";
  for (int i = 0; i < n; ++i) {
    m.segments.push_back({0.1 + 0.01 * i, 0.05 + 0.01 * (i % 3), 0.1 + 0.02 * i,
                          elongation && (i % 2 == 0)});
  }
  const int nq = m.nq();
  m.stiffness = 3.0 * Eigen::MatrixXd::Identity(nq, nq);
  m.damping = 3.0 * Eigen::MatrixXd::Identity(nq, nq);
  for (int i = 0; i < n; ++i) {
    if (m.segments[i].elongation) m.stiffness(m.offset(i) + 2, m.offset(i) + 2) = 300.0;
  }
  m.input_model = input;
  if (input == InputModel::kChambers) {
    m.chamber_moment_slope = 1.8e-6;
    m.chamber_gain.assign(m.nu(), 1.0);
  }
  ChooseQuadrature(&m);
  return m;
}

// A random configuration with bending angles up to max_angle per segment.
inline Eigen::VectorXd RandomConfiguration(const Model& m, std::mt19937_64* rng,
                                           double max_angle = 2.5) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < m.num_segments(); ++i) {
    const int a = m.offset(i);
    q[a] = uni(*rng) * max_angle * m.segments[i].radius / std::sqrt(2.0);
    q[a + 1] = uni(*rng) * max_angle * m.segments[i].radius / std::sqrt(2.0);
    if (m.dofs(i) == 3) q[a + 2] = 0.01 * uni(*rng);
  }
  return q;
}

}  // namespace softdob::testing

#endif  // SOFTDOB_TESTS_PROBLEMS_TEST_MODELS_H_
