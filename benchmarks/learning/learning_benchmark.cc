// Google Benchmark suite for softdob::learning. Shared fixture data: x ~ U(-1, 1)^6,
// y = sum_d sin(2 x_d + d) + 0.1 N(0, 1), seeded (same data every run).
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "learning/exact_gp.h"
#include "learning/multi_output_gp.h"
#include "learning/sparse_gp.h"
#include "learning/marginal_likelihood.h"
#include "learning/cholesky.h"
#include "learning/internal/dense_kernels.h"
#include "learning/kernels.h"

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
// calls at every L-BFGS step), ARD SE, constant mean, d = 6. Arguments: N, threads of the
// factorisations (1 or 2; same result).
void BM_LmlAndGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  Eigen::MatrixXd X, Y;
  MakeData(n, kDim, 1, 1, &X, &Y);
  const Eigen::MatrixXd Xt = X.transpose();
  const Eigen::VectorXd y = Y.col(0);
  const Eigen::VectorXd theta = TypicalTheta(kDim);
  LmlWorkspace ws;
  ws.threads = threads;
  Eigen::VectorXd g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcLogMarginalLikelihood(KernelType::kSquaredExponential,
                                                       MeanType::kConstant, JitterOptions(), Xt, y,
                                                       theta, &g, &ws));
  }
}
BENCHMARK(BM_LmlAndGradient)
    ->ArgsProduct({{500, 1000, 2000, 4000}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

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

// The phases of BM_LmlAndGradient on one thread (same data and theta): 0 = Gram matrix,
// 1 = Cholesky, 2 = inverse from the factor, 3 = gradient loop over the lower triangle.
void BM_LmlPhase(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int phase = static_cast<int>(state.range(1));
  Eigen::MatrixXd X, Y;
  MakeData(n, kDim, 1, 1, &X, &Y);
  const Eigen::MatrixXd Xt = X.transpose();
  const Kernel kernel(KernelType::kSquaredExponential, Hyperparameters::Unpack(TypicalTheta(kDim)));
  Eigen::MatrixXd K;
  kernel.CalcGram(Xt, &K);
  K.diagonal().array() += 0.01;
  Eigen::MatrixXd L = K;
  CholeskyInPlace(L);
  Eigen::MatrixXd Kinv = L;
  InvertFromCholeskyInPlace(Kinv);
  const Eigen::VectorXd alpha = Y.col(0);
  Eigen::MatrixXd A;
  Eigen::VectorXd gl(kDim);
  double gs = 0.0;
  for (auto _ : state) {
    switch (phase) {
      case 0: kernel.CalcGram(Xt, &A); break;
      case 1: A = K; CholeskyInPlace(A); break;
      case 2: A = L; InvertFromCholeskyInPlace(A); break;
      default:
        gl.setZero();
        ActiveDenseKernels().accumulate_lml_gradient(
            0, X.data(), n, X.outerStride(), kDim, kernel.inverse_squared_length_scales().data(),
            kernel.signal_variance(), Kinv.data(), Kinv.outerStride(), alpha.data(), &gs, gl.data());
    }
    benchmark::DoNotOptimize(A.data());
    benchmark::DoNotOptimize(gl.data());
  }
}
BENCHMARK(BM_LmlPhase)
    ->ArgsProduct({{1000, 2000}, {0, 1, 2, 3}})
    ->ArgNames({"N", "phase"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

Hyperparameters TypicalHyperparameters(int p) { return Hyperparameters::Unpack(TypicalTheta(p)); }

// One online append (bordered Cholesky, O(N^2)) to an exact GP holding N = 1000 samples,
// ARD SE, constant mean, d = 6. The model is rebuilt (untimed) whenever 64 appends have
// been made, so N stays within [1000, 1064); storage reserved as above.
void BM_ExactAppend(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd X, Y;
  MakeData(n + 64, kDim, 1, 2, &X, &Y);
  ExactGp::Options options;
  ExactGp gp(options, kDim);
  int k = 64;
  for (auto _ : state) {
    if (k == 64) {
      state.PauseTiming();
      gp.Compute(X.topRows(n), Y.col(0).head(n), TypicalHyperparameters(kDim));
      gp.Reserve(n + 64);
      k = 0;
      state.ResumeTiming();
    }
    gp.Append(X.row(n + k).transpose(), Y(n + k, 0));
    ++k;
  }
}
BENCHMARK(BM_ExactAppend)->Arg(1000)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Six-output model appends (what Algorithm 1 does at each steady state), storage reserved
// (MultiOutputGp::Reserve) so that no capacity doubling falls inside the timing.
void BM_MultiOutputAppend(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd X, Y;
  MakeData(n + 64, kDim, 6, 3, &X, &Y);
  MultiOutputGp gp(GpOptions{});
  const std::vector<Hyperparameters> h(6, TypicalHyperparameters(kDim));
  int k = 64;
  for (auto _ : state) {
    if (k == 64) {
      state.PauseTiming();
      gp.Compute(X.topRows(n), Y.topRows(n), h);
      gp.Reserve(n + 64);
      k = 0;
      state.ResumeTiming();
    }
    gp.Append(X.row(n + k).transpose(), Y.row(n + k).transpose());
    ++k;
  }
}
BENCHMARK(BM_MultiOutputAppend)->Arg(1000)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Issue 19's bound for Algorithm 1 online: one append to a sparse (VFE) model of N = 1000
// samples, 9 outputs (the paper arm's nq), M = 128 inducing inputs, O(r M^2) whatever N.
void BM_SparseAppend9Outputs(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd X, Y;
  MakeData(n + 256, kDim, 9, 6, &X, &Y);
  GpOptions options;
  options.num_inducing = 128;
  MultiOutputGp gp(options);
  gp.Compute(X.topRows(n), Y.topRows(n), std::vector<Hyperparameters>(9, TypicalHyperparameters(kDim)));
  int k = 0;
  for (auto _ : state) {
    if (k == 256) {
      state.PauseTiming();
      gp.Compute(X.topRows(n), Y.topRows(n), std::vector<Hyperparameters>(9, TypicalHyperparameters(kDim)));
      k = 0;
      state.ResumeTiming();
    }
    gp.Append(X.row(n + k).transpose(), Y.row(n + k).transpose());
    ++k;
  }
}
BENCHMARK(BM_SparseAppend9Outputs)->Arg(1000)->Arg(2000)->Unit(benchmark::kMicrosecond)->UseRealTime();

// Prediction, mean and variance for 6 outputs, sparse VFE with M inducing inputs out of
// N = 4000 samples (cost independent of N).
void BM_SparsePredict6Outputs(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const int n = 4000;
  Eigen::MatrixXd X, Y, Q, QY;
  MakeData(n, kDim, 6, 4, &X, &Y);
  MakeData(256, kDim, 6, 5, &Q, &QY);
  GpOptions options;
  options.num_inducing = m;
  MultiOutputGp gp(options);
  gp.Compute(X, Y, std::vector<Hyperparameters>(6, TypicalHyperparameters(kDim)));
  PredictWorkspace ws;
  Eigen::VectorXd mean(6), var(6);
  int i = 0;
  for (auto _ : state) {
    gp.Predict(Q.row(i).transpose(), &mean, &var, &ws);
    benchmark::DoNotOptimize(var.data());
    i = (i + 1) % Q.rows();
  }
}
BENCHMARK(BM_SparsePredict6Outputs)->Arg(256)->Unit(benchmark::kMicrosecond)->UseRealTime();

// For contrast: exact prediction (mean and variance, O(N^2)) for 6 outputs at N = 4000.
void BM_ExactPredict6Outputs(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd X, Y, Q, QY;
  MakeData(n, kDim, 6, 4, &X, &Y);
  MakeData(256, kDim, 6, 5, &Q, &QY);
  MultiOutputGp gp(GpOptions{});
  gp.Compute(X, Y, std::vector<Hyperparameters>(6, TypicalHyperparameters(kDim)));
  PredictWorkspace ws;
  Eigen::VectorXd mean(6), var(6);
  int i = 0;
  for (auto _ : state) {
    gp.Predict(Q.row(i).transpose(), &mean, &var, &ws);
    benchmark::DoNotOptimize(var.data());
    i = (i + 1) % Q.rows();
  }
}
BENCHMARK(BM_ExactPredict6Outputs)->Arg(4000)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The VFE bound and its gradient (one step of the sparse fit), N = 4000, M = 256.
void BM_VfeBoundAndGradient(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const int n = 4000;
  Eigen::MatrixXd X, Y;
  MakeData(n, kDim, 1, 1, &X, &Y);
  const Eigen::MatrixXd Zt = SelectInducingPoints(X, m, 1).transpose();
  const Eigen::MatrixXd Xt = X.transpose();
  const Eigen::VectorXd y = Y.col(0);
  const Eigen::VectorXd theta = TypicalTheta(kDim);
  VfeWorkspace ws;
  Eigen::VectorXd g;
  for (auto _ : state) {
    benchmark::DoNotOptimize(CalcVfeBound(KernelType::kSquaredExponential, MeanType::kConstant,
                                          JitterOptions(), Xt, y, Zt, theta, &g, &ws));
  }
}
BENCHMARK(BM_VfeBoundAndGradient)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace softdob::learning

BENCHMARK_MAIN();
