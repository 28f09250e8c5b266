#ifndef SOFTDOB_TESTS_LEARNING_TEST_UTIL_H_
#define SOFTDOB_TESTS_LEARNING_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "tests/test_matchers.h"

namespace softdob::learning::testing {

// The shared matrix comparison (tests/test_matchers.h) under this folder's name.
inline ::testing::AssertionResult CompareMatrices(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                                  double tolerance) {
  return softdob::testing::MatricesNear(a, b, tolerance);
}

// Synthetic data: x ~ U(-1, 1)^p, y = sum_d sin(2 x_d + d) + noise_sd * N(0, 1), seeded.
inline void MakeSyntheticData(int n, int p, double noise_sd, uint64_t seed, Eigen::MatrixXd* X,
                              Eigen::VectorXd* y) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  X->resize(n, p);
  y->resize(n);
  for (int i = 0; i < n; ++i) {
    double f = 0.0;
    for (int d = 0; d < p; ++d) {
      (*X)(i, d) = u(rng);
      f += std::sin(2.0 * (*X)(i, d) + d);
    }
    (*y)[i] = f + noise_sd * g(rng);
  }
}

}  // namespace softdob::learning::testing

#endif  // SOFTDOB_TESTS_LEARNING_TEST_UTIL_H_
