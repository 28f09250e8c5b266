#include "learning/marginal_likelihood.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>

#include "tests/learning/test_util.h"

namespace softdob::learning {
namespace {

Eigen::VectorXd Theta(double sf2, double l, double sn2) {
  return Eigen::Vector3d(std::log(sf2), std::log(l), std::log(sn2));
}

// Two points x = 0, 1 (p = 1), sigma_f^2 = 1, l = 1, sigma_n^2 = 0.1:
//   K = [1.1 c; c 1.1], c = k(0, 1), det K = 1.21 - c^2,
//   y = (1, -1): y^T K^-1 y = (1.1 + 1.1 + 2c) / det K,
//   log p = -1/2 y^T K^-1 y - 1/2 log det K - log(2 pi).
double HandLml(double c) {
  const double det = 1.21 - c * c;
  const double quad = (2.2 + 2.0 * c) / det;
  return -0.5 * quad - 0.5 * std::log(det) - std::log(2.0 * std::numbers::pi);
}

TEST(MarginalLikelihoodTest, HandComputedTwoPointCase) {
  const Eigen::MatrixXd Xt = (Eigen::MatrixXd(1, 2) << 0.0, 1.0).finished();
  const Eigen::VectorXd y = Eigen::Vector2d(1.0, -1.0);
  LmlWorkspace ws;
  const double se = CalcLogMarginalLikelihood(KernelType::kSquaredExponential, MeanType::kZero,
                                              JitterOptions(), Xt, y, Theta(1, 1, 0.1), nullptr, &ws);
  EXPECT_NEAR(se, HandLml(std::exp(-0.5)), 1e-14);
  const double s = std::sqrt(5.0);
  const double matern = CalcLogMarginalLikelihood(KernelType::kMatern52, MeanType::kZero,
                                                  JitterOptions(), Xt, y, Theta(1, 1, 0.1), nullptr, &ws);
  EXPECT_NEAR(matern, HandLml((1 + s + s * s / 3) * std::exp(-s)), 1e-14);
  // Constant mean: by symmetry beta_hat = (3 + 1) / 2 = 2, so y = (3, 1) has the residual
  // (1, -1) and the same profiled likelihood.
  const Eigen::VectorXd y2 = Eigen::Vector2d(3.0, 1.0);
  const double constant = CalcLogMarginalLikelihood(KernelType::kSquaredExponential, MeanType::kConstant,
                                                    JitterOptions(), Xt, y2, Theta(1, 1, 0.1), nullptr, &ws);
  EXPECT_NEAR(constant, HandLml(std::exp(-0.5)), 1e-14);
  ASSERT_EQ(ws.beta.size(), 1);
  EXPECT_NEAR(ws.beta[0], 2.0, 1e-14);
}

class LmlGradientTest
    : public ::testing::TestWithParam<std::tuple<KernelType, MeanType>> {};

// Central differences with step h = 1e-5 (in log units): truncation error h^2/6 |f'''|
// ~ 1e-10 |f'''| and round-off about eps |f| / h ~ 1e-16 * 1e2 / 1e-5 = 1e-9 for |f| ~ 1e2,
// so an absolute error of 1e-6 (scaled by max(1, |g|)) leaves three orders of margin while
// any wrong analytic term (errors of order |g|) fails.
TEST_P(LmlGradientTest, MatchesCentralDifferences) {
  const auto [kernel, mean] = GetParam();
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  testing::MakeSyntheticData(40, 3, 0.1, 7, &X, &y);
  y.array() += 1.5;
  // Include a duplicate input (r = 0 for a pair).
  X.row(5) = X.row(6);
  const Eigen::MatrixXd Xt = X.transpose();
  Eigen::VectorXd theta(5);
  theta << std::log(1.3), std::log(0.6), std::log(1.4), std::log(0.9), std::log(0.02);
  LmlWorkspace ws;
  Eigen::VectorXd g;
  CalcLogMarginalLikelihood(kernel, mean, JitterOptions(), Xt, y, theta, &g, &ws);
  ASSERT_EQ(g.size(), 5);
  ASSERT_EQ(ws.jitter, 0.0);
  const double h = 1e-5;
  for (int j = 0; j < theta.size(); ++j) {
    Eigen::VectorXd tp = theta, tm = theta;
    tp[j] += h;
    tm[j] -= h;
    const double fp = CalcLogMarginalLikelihood(kernel, mean, JitterOptions(), Xt, y, tp, nullptr, &ws);
    const double fm = CalcLogMarginalLikelihood(kernel, mean, JitterOptions(), Xt, y, tm, nullptr, &ws);
    const double fd = (fp - fm) / (2.0 * h);
    EXPECT_NEAR(g[j], fd, 1e-6 * std::max(1.0, std::abs(fd)))
        << "hyperparameter " << j << " kernel " << KernelName(kernel) << " mean " << MeanName(mean);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllKernelsAndMeans, LmlGradientTest,
    ::testing::Combine(::testing::Values(KernelType::kSquaredExponential, KernelType::kMatern52),
                       ::testing::Values(MeanType::kZero, MeanType::kConstant, MeanType::kLinear)),
    [](const auto& info) {
      return KernelName(std::get<0>(info.param)) + "_" + MeanName(std::get<1>(info.param));
    });

}  // namespace
}  // namespace softdob::learning
