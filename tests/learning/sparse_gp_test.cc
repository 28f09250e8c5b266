#include "learning/sparse_gp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "learning/exact_gp.h"
#include "learning/marginal_likelihood.h"
#include "tests/learning/test_util.h"

namespace softdob::learning {
namespace {

using testing::CompareMatrices;
using testing::MakeSyntheticData;

Eigen::VectorXd Theta(double sf2, const std::vector<double>& l, double sn2) {
  Eigen::VectorXd t(l.size() + 2);
  t[0] = std::log(sf2);
  for (size_t d = 0; d < l.size(); ++d) t[d + 1] = std::log(l[d]);
  t[l.size() + 1] = std::log(sn2);
  return t;
}

class VfeGradientTest : public ::testing::TestWithParam<std::tuple<KernelType, MeanType>> {};

// Same step and tolerance argument as the exact likelihood (marginal_likelihood_test.cc).
TEST_P(VfeGradientTest, MatchesCentralDifferences) {
  const auto [kernel, mean] = GetParam();
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  MakeSyntheticData(60, 3, 0.1, 17, &X, &y);
  y.array() += 0.7;
  const Eigen::MatrixXd Z = SelectInducingPoints(X, 15, 3);
  const Eigen::VectorXd theta = Theta(1.4, {0.9, 1.3, 0.7}, 0.03);
  VfeWorkspace ws;
  Eigen::VectorXd g;
  CalcVfeBound(kernel, mean, JitterOptions(), X.transpose(), y, Z.transpose(), theta, &g, &ws);
  ASSERT_EQ(ws.jitter, 0.0);
  const double h = 1e-5;
  for (int j = 0; j < theta.size(); ++j) {
    Eigen::VectorXd tp = theta, tm = theta;
    tp[j] += h;
    tm[j] -= h;
    const double fp = CalcVfeBound(kernel, mean, JitterOptions(), X.transpose(), y, Z.transpose(),
                                   tp, nullptr, &ws);
    const double fm = CalcVfeBound(kernel, mean, JitterOptions(), X.transpose(), y, Z.transpose(),
                                   tm, nullptr, &ws);
    const double fd = (fp - fm) / (2.0 * h);
    EXPECT_NEAR(g[j], fd, 1e-6 * std::max(1.0, std::abs(fd)))
        << "hyperparameter " << j << " kernel " << KernelName(kernel) << " mean " << MeanName(mean);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllKernelsAndMeans, VfeGradientTest,
    ::testing::Combine(::testing::Values(KernelType::kSquaredExponential, KernelType::kMatern52),
                       ::testing::Values(MeanType::kZero, MeanType::kConstant, MeanType::kLinear)),
    [](const auto& info) {
      return KernelName(std::get<0>(info.param)) + "_" + MeanName(std::get<1>(info.param));
    });

// With Z = X, Qnn = Knn: the bound is the exact log marginal likelihood and the
// predictions are the exact GP's (no jitter on Kmm, so the same matrices).
TEST(SparseGpTest, InducingPointsAtTheDataEqualExactGp) {
  for (KernelType kernel : {KernelType::kSquaredExponential, KernelType::kMatern52}) {
    for (MeanType mean : {MeanType::kZero, MeanType::kConstant, MeanType::kLinear}) {
      Eigen::MatrixXd X;
      Eigen::VectorXd y;
      MakeSyntheticData(40, 2, 0.1, 4, &X, &y);
      Hyperparameters h = Hyperparameters::Unpack(Theta(1.2, {0.3, 0.4}, 0.01));
      SparseGp::Options so;
      so.kernel = kernel;
      so.mean = mean;
      SparseGp sparse(so, 2);
      sparse.Compute(X, X, y, h);
      ASSERT_EQ(sparse.jitter(), 0.0);
      ExactGp::Options eo;
      eo.kernel = kernel;
      eo.mean = mean;
      ExactGp exact(eo, 2);
      exact.Compute(X, y, h);
      EXPECT_NEAR(sparse.log_marginal_likelihood(), exact.log_marginal_likelihood(),
                  1e-8 * std::abs(exact.log_marginal_likelihood()));
      EXPECT_TRUE(CompareMatrices(sparse.beta(), exact.beta(), 1e-8));
      PredictWorkspace ws;
      const Eigen::MatrixXd Q = Eigen::MatrixXd::Random(25, 2);
      for (int i = 0; i < Q.rows(); ++i) {
        const Eigen::VectorXd x = Q.row(i).transpose();
        double ms, vs, me, ve;
        sparse.Predict(x.data(), &ms, &vs, &ws);
        exact.Predict(x.data(), &me, &ve, &ws);
        EXPECT_NEAR(ms, me, 1e-8);
        EXPECT_NEAR(vs, ve, 1e-8);
      }
    }
  }
}

TEST(SparseGpTest, StatisticsMatchBoundFunctionAndAppendMatchesBatch) {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  MakeSyntheticData(200, 3, 0.1, 9, &X, &y);
  const Eigen::MatrixXd Z = SelectInducingPoints(X, 30, 1);
  const Eigen::VectorXd theta = Theta(1.1, {0.8, 0.9, 1.0}, 0.02);
  for (MeanType mean : {MeanType::kZero, MeanType::kConstant, MeanType::kLinear}) {
    SparseGp::Options so;
    so.kernel = KernelType::kMatern52;
    so.mean = mean;
    SparseGp batch(so, 3);
    batch.Compute(Z, X, y, Hyperparameters::Unpack(theta));
    VfeWorkspace ws;
    const double bound = CalcVfeBound(so.kernel, mean, so.jitter, X.transpose(), y, Z.transpose(),
                                      theta, nullptr, &ws);
    EXPECT_NEAR(batch.log_marginal_likelihood(), bound, 1e-9 * std::abs(bound));
    SparseGp online(so, 3);
    online.Compute(Z, X.topRows(20), y.head(20), Hyperparameters::Unpack(theta));
    for (int i = 20; i < 200; ++i) online.Append(X.row(i).transpose(), y[i]);
    EXPECT_EQ(online.num_samples(), 200);
    EXPECT_NEAR(online.log_marginal_likelihood(), batch.log_marginal_likelihood(),
                1e-9 * std::abs(bound));
    PredictWorkspace pw;
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Random(20, 3);
    for (int i = 0; i < Q.rows(); ++i) {
      const Eigen::VectorXd x = Q.row(i).transpose();
      double m1, v1, m2, v2;
      online.Predict(x.data(), &m1, &v1, &pw);
      batch.Predict(x.data(), &m2, &v2, &pw);
      EXPECT_NEAR(m1, m2, 1e-9);
      EXPECT_NEAR(v1, v2, 1e-9);
    }
  }
}

TEST(SparseGpTest, InducingSelectionIsSeededAndSkipsDuplicates) {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  MakeSyntheticData(500, 2, 0.1, 2, &X, &y);
  const Eigen::MatrixXd a = SelectInducingPoints(X, 40, 5);
  const Eigen::MatrixXd b = SelectInducingPoints(X, 40, 5);
  EXPECT_TRUE(CompareMatrices(a, b, 0.0));
  EXPECT_EQ(a.rows(), 40);
  // Only 5 distinct rows, repeated: 5 inducing points, all distinct.
  Eigen::MatrixXd D(50, 2);
  for (int i = 0; i < 50; ++i) D.row(i) = X.row(i % 5);
  const Eigen::MatrixXd z = SelectInducingPoints(D, 10, 1);
  ASSERT_EQ(z.rows(), 5);
  std::set<std::pair<double, double>> distinct;
  for (int i = 0; i < z.rows(); ++i) distinct.insert({z(i, 0), z(i, 1)});
  EXPECT_EQ(distinct.size(), 5u);
}

}  // namespace
}  // namespace softdob::learning
