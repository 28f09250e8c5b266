#include "learning/exact_gp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "learning/errors.h"
#include "learning/gp_fit.h"
#include "learning/marginal_likelihood.h"
#include "tests/learning/test_util.h"

namespace softdob::learning {
namespace {

using testing::CompareMatrices;
using testing::MakeSyntheticData;

Hyperparameters H3(double sf2, double l, double sn2, int p) {
  Hyperparameters h;
  h.log_signal_variance = std::log(sf2);
  h.log_length_scales = Eigen::VectorXd::Constant(p, std::log(l));
  h.log_noise_variance = std::log(sn2);
  return h;
}

TEST(ExactGpTest, LmlMatchesMarginalLikelihoodFunction) {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  MakeSyntheticData(60, 2, 0.1, 3, &X, &y);
  ExactGp::Options options;
  options.mean = MeanType::kLinear;
  ExactGp gp(options, 2);
  const Hyperparameters h = H3(1.2, 0.7, 0.01, 2);
  gp.Compute(X, y, h);
  LmlWorkspace ws;
  const double lml = CalcLogMarginalLikelihood(options.kernel, options.mean, options.jitter,
                                               X.transpose(), y, h.Pack(), nullptr, &ws);
  EXPECT_NEAR(gp.log_marginal_likelihood(), lml, 1e-10);
}

// Bordered append from 10 to 150 samples (capacity grows 16 -> 32 -> 64 -> 128 -> 256)
// against one batch factorisation: predictions and likelihood equal to round-off.
TEST(ExactGpTest, AppendEqualsBatchRefit) {
  for (MeanType mean : {MeanType::kZero, MeanType::kConstant, MeanType::kLinear}) {
    Eigen::MatrixXd X;
    Eigen::VectorXd y;
    MakeSyntheticData(150, 3, 0.1, 11, &X, &y);
    ExactGp::Options options;
    options.kernel = KernelType::kMatern52;
    options.mean = mean;
    const Hyperparameters h = H3(1.0, 0.8, 0.01, 3);
    ExactGp online(options, 3);
    online.Compute(X.topRows(10), y.head(10), h);
    for (int i = 10; i < 150; ++i) online.Append(X.row(i).transpose(), y[i]);
    EXPECT_EQ(online.num_samples(), 150);
    EXPECT_EQ(online.capacity(), 256);
    online.Reserve(300);
    EXPECT_GE(online.capacity(), 300);
    ExactGp batch(options, 3);
    batch.Compute(X, y, h);
    EXPECT_NEAR(online.log_marginal_likelihood(), batch.log_marginal_likelihood(), 1e-9);
    EXPECT_TRUE(CompareMatrices(online.beta(), batch.beta(), 1e-10));
    PredictWorkspace ws;
    Eigen::MatrixXd Q = Eigen::MatrixXd::Random(20, 3);
    for (int i = 0; i < Q.rows(); ++i) {
      const Eigen::VectorXd x = Q.row(i).transpose();
      double m1, v1, m2, v2;
      online.Predict(x.data(), &m1, &v1, &ws);
      batch.Predict(x.data(), &m2, &v2, &ws);
      EXPECT_NEAR(m1, m2, 1e-10);
      EXPECT_NEAR(v1, v2, 1e-10);
    }
  }
}

// Exact duplicates (and near duplicates 1e-12 apart) with a fitted noise: no NaN anywhere.
TEST(ExactGpTest, DuplicateInputsFitWithoutNaN) {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  MakeSyntheticData(40, 2, 0.05, 5, &X, &y);
  for (int i = 0; i < 10; ++i) {
    X.row(20 + i) = X.row(i);                                       // exact duplicate input
    X.row(30 + i) = X.row(i).array() + 1e-12;                        // near duplicate
  }
  for (KernelType kernel : {KernelType::kSquaredExponential, KernelType::kMatern52}) {
    FitOptions fit;
    fit.restarts = 3;
    const FitSummary summary = FitExactHyperparameters(kernel, MeanType::kConstant, JitterOptions(),
                                                       X.transpose(), y, fit);
    ASSERT_TRUE(summary.success()) << summary.BriefReport();
    ExactGp::Options options;
    options.kernel = kernel;
    ExactGp gp(options, 2);
    gp.Compute(X, y, Hyperparameters::Unpack(summary.theta));
    EXPECT_TRUE(std::isfinite(gp.log_marginal_likelihood()));
    PredictWorkspace ws;
    double m, v;
    const Eigen::VectorXd x0 = X.row(0).transpose();
    gp.Predict(x0.data(), &m, &v, &ws);
    EXPECT_TRUE(std::isfinite(m));
    EXPECT_TRUE(std::isfinite(v));
    // The same duplicate appended online with a noise-free-ish model: no NaN either.
    ExactGp tiny(options, 2);
    tiny.Compute(X, y, H3(1.0, 0.5, 1e-300, 2));
    tiny.Append(x0, y[0]);
    tiny.Predict(x0.data(), &m, &v, &ws);
    EXPECT_TRUE(std::isfinite(m) && std::isfinite(v));
    EXPECT_GT(tiny.jitter(), 0.0);
  }
}

TEST(ExactGpTest, NonPositiveDefiniteTriggersJitterThenClearError) {
  // All inputs identical and sigma_n^2 = 1e-30: K is rank one.
  const Eigen::MatrixXd X = Eigen::MatrixXd::Constant(30, 2, 0.5);
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(30, 0.0, 1.0);
  ExactGp gp(ExactGp::Options(), 2);
  gp.Compute(X, y, H3(1.0, 1.0, 1e-30, 2));
  EXPECT_GT(gp.jitter(), 0.0);
  EXPECT_TRUE(std::isfinite(gp.log_marginal_likelihood()));
  // With the escalation capped far below what is needed, a clear error instead.
  ExactGp::Options capped;
  capped.jitter.initial_relative = 1e-30;
  capped.jitter.growth = 2.0;
  capped.jitter.max_tries = 3;
  ExactGp gp2(capped, 2);
  try {
    gp2.Compute(X, y, H3(1.0, 1.0, 1e-30, 2));
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
}

TEST(ExactGpTest, BadInputErrors) {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  MakeSyntheticData(10, 2, 0.1, 1, &X, &y);
  ExactGp gp(ExactGp::Options(), 2);
  const Hyperparameters h = H3(1, 1, 0.01, 2);
  X(7, 1) = std::nan("");
  try {
    gp.Compute(X, y, h);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.row(), 7);
    EXPECT_NE(std::string(e.what()).find("training row 7"), std::string::npos) << e.what();
  }
  X(7, 1) = 0.0;
  y[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(gp.Compute(X, y, h), DataError);
  y[3] = 0.0;
  EXPECT_THROW(gp.Compute(X.topRows(1), y.head(1), h), DataError);             // < 2 samples
  EXPECT_THROW(gp.Compute(X, y.head(9), h), DataError);                        // N mismatch
  EXPECT_THROW(gp.Compute(Eigen::MatrixXd::Zero(10, 3), y, h), DataError);     // p mismatch
  gp.Compute(X, y, h);
  EXPECT_THROW(gp.Append(Eigen::VectorXd::Zero(3), 1.0), DataError);
  EXPECT_THROW(gp.Append(Eigen::VectorXd::Zero(2), std::nan("")), DataError);
}

// 95 % predictive intervals (latent variance + fitted noise) on 2000 held-out points.
// The held-out indicator is Bernoulli(0.95) if the model is calibrated: sd of the fraction
// sqrt(0.95 * 0.05 / 2000) = 0.005, so [0.93, 0.97] is a +-4 sd band that a calibrated
// fit passes and an over/under-confident one (e.g. noise off by 2x: 0.68 or 0.999) fails.
TEST(ExactGpTest, PredictiveIntervalsCoverHeldOutPoints) {
  Eigen::MatrixXd X, Xs;
  Eigen::VectorXd y, ys;
  MakeSyntheticData(300, 2, 0.1, 21, &X, &y);
  MakeSyntheticData(2000, 2, 0.1, 22, &Xs, &ys);
  for (KernelType kernel : {KernelType::kSquaredExponential, KernelType::kMatern52}) {
    FitOptions fit;
    const FitSummary summary =
        FitExactHyperparameters(kernel, MeanType::kConstant, JitterOptions(), X.transpose(), y, fit);
    ASSERT_TRUE(summary.success());
    ExactGp::Options options;
    options.kernel = kernel;
    ExactGp gp(options, 2);
    gp.Compute(X, y, Hyperparameters::Unpack(summary.theta));
    EXPECT_NEAR(std::sqrt(gp.noise_variance()), 0.1, 0.02);
    PredictWorkspace ws;
    int inside = 0;
    for (int i = 0; i < Xs.rows(); ++i) {
      const Eigen::VectorXd x = Xs.row(i).transpose();
      double m, v;
      gp.Predict(x.data(), &m, &v, &ws);
      const double sd = std::sqrt(v + gp.noise_variance());
      inside += std::abs(ys[i] - m) <= 1.959964 * sd ? 1 : 0;
    }
    const double coverage = inside / static_cast<double>(Xs.rows());
    EXPECT_GE(coverage, 0.93) << KernelName(kernel);
    EXPECT_LE(coverage, 0.97) << KernelName(kernel);
  }
}

TEST(GpFitTest, SeededRestartsAreDeterministicAndThreadIndependent) {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
  MakeSyntheticData(80, 3, 0.1, 8, &X, &y);
  FitOptions fit;
  fit.restarts = 4;
  fit.seed = 42;
  const FitSummary a = FitExactHyperparameters(KernelType::kMatern52, MeanType::kConstant,
                                               JitterOptions(), X.transpose(), y, fit);
  const FitSummary b = FitExactHyperparameters(KernelType::kMatern52, MeanType::kConstant,
                                               JitterOptions(), X.transpose(), y, fit);
  fit.num_threads = 2;
  const FitSummary c = FitExactHyperparameters(KernelType::kMatern52, MeanType::kConstant,
                                               JitterOptions(), X.transpose(), y, fit);
  ASSERT_TRUE(a.success());
  EXPECT_EQ(a.restarts.size(), 4u);
  EXPECT_TRUE(CompareMatrices(a.theta, b.theta, 0.0));
  EXPECT_TRUE(CompareMatrices(a.theta, c.theta, 0.0));
  EXPECT_EQ(a.log_marginal_likelihood, c.log_marginal_likelihood);
  for (const RestartSummary& r : a.restarts) {
    EXPECT_LE(r.log_marginal_likelihood, a.log_marginal_likelihood);
  }
  // The best start is at least as good as the default start 0.
  EXPECT_GE(a.log_marginal_likelihood, a.restarts[0].log_marginal_likelihood);
  // A different seed gives different starts 1..3.
  fit.seed = 43;
  const FitSummary d = FitExactHyperparameters(KernelType::kMatern52, MeanType::kConstant,
                                               JitterOptions(), X.transpose(), y, fit);
  EXPECT_FALSE(CompareMatrices(a.restarts[1].initial_theta, d.restarts[1].initial_theta, 1e-3));
}

// A likelihood that fails (throws) in part of the space: the fit does not throw, the
// failing start is reported unusable, others still succeed.
TEST(GpFitTest, FailingObjectiveIsReportedNotThrown) {
  auto make = []() -> LmlObjective {
    return [](const Eigen::VectorXd& theta, Eigen::VectorXd* g) {
      if (theta[0] > 0.5) throw NumericalError("synthetic failure");
      if (theta[0] < -3.0) return std::nan("");
      // LML = -(theta - 0.2)^2 summed, max at 0.2.
      *g = -2.0 * (theta.array() - 0.2).matrix();
      return -(theta.array() - 0.2).square().sum();
    };
  };
  ThetaBox box{Eigen::VectorXd::Constant(2, -10), Eigen::VectorXd::Constant(2, 10)};
  FitOptions fit;
  fit.restarts = 12;
  fit.restart_spread = 3.0;
  const FitSummary s = MaximizeLogMarginalLikelihood(make, Eigen::VectorXd::Zero(2), box, fit);
  ASSERT_TRUE(s.success()) << s.BriefReport();
  EXPECT_NEAR(s.theta[0], 0.2, 1e-4);
  int unusable = 0;
  for (const RestartSummary& r : s.restarts) unusable += r.usable ? 0 : 1;
  // With seed 1, starts land in the throwing region (theta_0 > 0.5) and the NaN region
  // (theta_0 < -3): those are reported, the others reach the maximum.
  EXPECT_GT(unusable, 0);
  EXPECT_LT(unusable, 12);
}

}  // namespace
}  // namespace softdob::learning
