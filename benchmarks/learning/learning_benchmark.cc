// Google Benchmark suite for softdob::learning. Shared fixture data: x ~ U(-1, 1)^6,
// y = sum_d sin(2 x_d + d) + 0.1 N(0, 1), seeded (same data every run).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "learning/exact_gp.h"
#include "learning/marginal_likelihood.h"

namespace softdob::learning {
namespace {

constexpr int kDim = 6;

void MakeData(int n, int p, int r, uint64_t seed, Eigen::MatrixXd* X, Eigen::MatrixXd* Y) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  X->resize(n, p);
  Y->resize(n, r);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < p; ++d) (*X)(i, d) = u(rng);
    for (int j = 0; j < r; ++j) {
      double f = 0.0;
      for (int d = 0; d < p; ++d) f += std::sin((2.0 + 0.3 * j) * (*X)(i, d) + d);
      (*Y)(i, j) = f + 0.1 * g(rng);
    }
  }
}

Eigen::VectorXd TypicalTheta(int p) {
  Eigen::VectorXd theta(p + 2);
  theta[0] = std::log(2.0);
  theta.segment(1, p).setConstant(std::log(0.8));
  theta[p + 1] = std::log(0.01);
  return theta;
}

// One evaluation of the log marginal likelihood and its analytic gradient (what the fit
// calls at every L-BFGS step), ARD SE, constant mean, d = 6.
void BM_LmlAndGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd X, Y;
  MakeData(n, kDim, 1, 1, &X, &Y);
  const Eigen::MatrixXd Xt = X.transpose();
  const Eigen::VectorXd y = Y.col(0);
  const Eigen::VectorXd theta = TypicalTheta(kDim);
  LmlWorkspace ws;
  Eigen::VectorXd g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcLogMarginalLikelihood(KernelType::kSquaredExponential,
                                                       MeanType::kConstant, JitterOptions(), Xt, y,
                                                       theta, &g, &ws));
  }
}
BENCHMARK(BM_LmlAndGradient)->Arg(500)->Arg(1000)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond)->UseRealTime();

// Value only (Cholesky and GLS mean), for reference.
void BM_LmlValue(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd X, Y;
  MakeData(n, kDim, 1, 1, &X, &Y);
  const Eigen::MatrixXd Xt = X.transpose();
  const Eigen::VectorXd y = Y.col(0);
  const Eigen::VectorXd theta = TypicalTheta(kDim);
  LmlWorkspace ws;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcLogMarginalLikelihood(KernelType::kSquaredExponential,
                                                       MeanType::kConstant, JitterOptions(), Xt, y,
                                                       theta, nullptr, &ws));
  }
}
BENCHMARK(BM_LmlValue)->Arg(1000)->Arg(4000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace softdob::learning

BENCHMARK_MAIN();
