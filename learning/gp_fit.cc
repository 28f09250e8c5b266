#include "learning/gp_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <atomic>
#include <memory>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "learning/errors.h"
#include "learning/marginal_likelihood.h"
#include "learning/sparse_gp.h"

namespace softdob::learning {

bool FitOptions::IsValid(std::string* error) const {
  if (restarts < 1) { *error = "restarts must be >= 1"; return false; }
  if (!(restart_spread >= 0.0)) { *error = "restart_spread must be >= 0"; return false; }
  if (max_iterations < 1) { *error = "max_iterations must be >= 1"; return false; }
  if (!(function_tolerance > 0.0) || !(gradient_tolerance > 0.0) || !(parameter_tolerance > 0.0)) {
    *error = "tolerances must be positive";
    return false;
  }
  if (!(bound_penalty >= 0.0)) { *error = "bound_penalty must be >= 0"; return false; }
  if (num_threads < 1) { *error = "num_threads must be >= 1"; return false; }
  for (double l : min_length_scales) {
    if (!(l >= 0.0) || !std::isfinite(l)) { *error = "min_length_scales must be >= 0 and finite"; return false; }
  }
  if (!(min_noise_variance >= 0.0) || !std::isfinite(min_noise_variance)) {
    *error = "min_noise_variance must be >= 0 and finite";
    return false;
  }
  return true;
}

std::string FitSummary::BriefReport() const {
  std::ostringstream out;
  int usable = 0;
  for (const RestartSummary& r : restarts) usable += r.usable ? 1 : 0;
  out << "fit: " << usable << "/" << restarts.size() << " starts usable";
  if (success()) {
    out << ", best start " << best << ", log marginal likelihood " << log_marginal_likelihood;
  } else {
    out << ", no usable start";
  }
  out << ", " << seconds << " s";
  return out.str();
}

namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// cost = -LML(theta) + penalty * |theta - clamp(theta, box)|^2. A failed or non-finite
// evaluation returns false, which ceres' line search treats as an infinite cost (it
// shortens the step and keeps going): the "NaN objective -> +inf" rule.
class NegativeLmlFunction : public ceres::FirstOrderFunction {
 public:
  NegativeLmlFunction(LmlObjective objective, const ThetaBox& box, double penalty, int* evaluations)
      : objective_(std::move(objective)), box_(box), penalty_(penalty), evaluations_(evaluations) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    ++*evaluations_;
    const Eigen::Index k = box_.lower.size();
    const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(parameters, k);
    Eigen::VectorXd g(k);
    double lml;
    try {
      lml = objective_(theta, &g);
    } catch (const NumericalError& e) {
      VLOG(2) << "objective failed: " << e.what();
      *cost = std::numeric_limits<double>::infinity();
      return false;
    }
    if (!std::isfinite(lml) || !g.allFinite()) {
      *cost = std::numeric_limits<double>::infinity();
      return false;
    }
    history_.emplace_back(theta, lml);
    const Eigen::VectorXd outside =
        theta - theta.cwiseMax(box_.lower).cwiseMin(box_.upper);
    *cost = -lml + penalty_ * outside.squaredNorm();
    if (gradient != nullptr) {
      Eigen::Map<Eigen::VectorXd>(gradient, k) = -g + 2.0 * penalty_ * outside;
    }
    return true;
  }
  int NumParameters() const override { return static_cast<int>(box_.lower.size()); }

  // The log marginal likelihood of an earlier successful evaluation at exactly theta (the
  // objective is deterministic: re-evaluating gives the same bits), or false.
  bool Lookup(const Eigen::VectorXd& theta, double* lml) const {
    for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
      if (it->first == theta) {
        *lml = it->second;
        return true;
      }
    }
    return false;
  }

 private:
  LmlObjective objective_;
  ThetaBox box_;
  double penalty_;
  int* evaluations_;  // owned by the caller's RestartSummary (one function per start)
  mutable std::vector<std::pair<Eigen::VectorXd, double>> history_;  // successful evaluations
};

// Uniform in [0, 1) from 53 random bits: the same numbers on every standard library.
double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

// Progress for long fits: one glog line every 10 L-BFGS iterations of a start.
class ProgressCallback : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(int start) : start_(start) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration > 0 && s.iteration % 10 == 0) {
      LOG(INFO) << "start " << start_ + 1 << ", iteration " << s.iteration << ": objective "
                << s.cost << ", gradient max norm " << s.gradient_max_norm << ", "
                << s.cumulative_time_in_seconds << " s";
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  int start_;
};

void RunStart(const LmlObjective& objective, const ThetaBox& box, const FitOptions& options,
              int start, RestartSummary* out) {
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::VectorXd theta = out->initial_theta;
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.use_approximate_eigenvalue_bfgs_scaling = true;
  ProgressCallback progress(start);
  if (options.log_progress) solver_options.callbacks.push_back(&progress);
  auto* function = new NegativeLmlFunction(objective, box, options.bound_penalty, &out->evaluations);
  ceres::GradientProblem problem(function);  // owns function
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, problem, theta.data(), &summary);
  out->iterations = static_cast<int>(summary.iterations.size());
  out->message = summary.message;
  out->theta = theta;
  // The unpenalised LML at the final point (ceres reports the penalised cost): the final
  // point is an evaluated iterate, so normally looked up (saves one full evaluation per
  // start); otherwise evaluated again.
  try {
    double lml;
    Eigen::VectorXd g;
    if (!function->Lookup(theta, &lml)) lml = objective(theta, &g);
    out->usable = std::isfinite(lml) && summary.termination_type != ceres::FAILURE;
    out->log_marginal_likelihood = out->usable ? lml : -std::numeric_limits<double>::infinity();
  } catch (const NumericalError& e) {
    out->usable = false;
    out->message += std::string("; final point failed: ") + e.what();
  }
  if (!out->usable) out->theta = out->initial_theta;
  out->seconds = Seconds(t0);
}

}  // namespace

FitSummary MaximizeLogMarginalLikelihood(const std::function<LmlObjective()>& make_objective,
                                         const Eigen::VectorXd& theta0, const ThetaBox& box,
                                         const FitOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK_EQ(box.lower.size(), theta0.size());
  CHECK_EQ(box.upper.size(), theta0.size());
  const auto t0 = std::chrono::steady_clock::now();

  FitSummary summary;
  summary.restarts.resize(options.restarts);
  std::mt19937_64 rng(options.seed);
  for (int k = 0; k < options.restarts; ++k) {
    Eigen::VectorXd start = theta0;
    if (k > 0) {
      for (Eigen::Index i = 0; i < start.size(); ++i) {
        start[i] += options.restart_spread * (2.0 * Uniform01(&rng) - 1.0);
      }
    }
    summary.restarts[k].initial_theta = start.cwiseMax(box.lower).cwiseMin(box.upper);
  }

  std::atomic<int> next{0};
  auto worker = [&]() {
    const LmlObjective objective = make_objective();
    for (int k = next++; k < options.restarts; k = next++) {
      RunStart(objective, box, options, k, &summary.restarts[k]);
      if (options.log_progress) {
        const RestartSummary& r = summary.restarts[k];
        LOG(INFO) << "start " << k + 1 << "/" << options.restarts << ": log marginal likelihood "
                  << r.log_marginal_likelihood << ", " << r.iterations << " iterations, "
                  << r.seconds << " s" << (r.usable ? "" : " (unusable: " + r.message + ")");
      }
    }
  };
  const int threads = std::min(options.num_threads, options.restarts);
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }

  summary.theta = summary.restarts[0].initial_theta;
  for (int k = 0; k < options.restarts; ++k) {
    const RestartSummary& r = summary.restarts[k];
    if (r.usable && r.log_marginal_likelihood > summary.log_marginal_likelihood) {
      summary.best = k;
      summary.log_marginal_likelihood = r.log_marginal_likelihood;
      summary.theta = r.theta;
    }
  }
  summary.seconds = Seconds(t0);
  return summary;
}

namespace {

void Spreads(const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y, Eigen::VectorXd* s, double* v) {
  const Eigen::Index n = Xt.cols();
  CHECK_GE(n, 1);
  *s = Eigen::VectorXd(Xt.rows());
  for (Eigen::Index d = 0; d < Xt.rows(); ++d) {
    const double mean = Xt.row(d).mean();
    const double sd = std::sqrt((Xt.row(d).array() - mean).square().sum() / static_cast<double>(n));
    (*s)[d] = (sd > 0.0 && std::isfinite(sd)) ? sd : 1.0;
  }
  const double ym = y.mean();
  *v = (y.array() - ym).square().sum() / static_cast<double>(n);
  if (!(*v > 0.0) || !std::isfinite(*v)) *v = 1.0;
}

}  // namespace

Eigen::VectorXd DefaultTheta(const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y) {
  Eigen::VectorXd s;
  double v;
  Spreads(Xt, y, &s, &v);
  const Eigen::Index p = Xt.rows();
  Eigen::VectorXd theta(p + 2);
  theta[0] = std::log(v);
  theta.segment(1, p) = s.array().log();
  theta[p + 1] = std::log(0.01 * v);
  return theta;
}

ThetaBox DefaultThetaBox(const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y) {
  Eigen::VectorXd s;
  double v;
  Spreads(Xt, y, &s, &v);
  const Eigen::Index p = Xt.rows();
  ThetaBox box;
  box.lower.resize(p + 2);
  box.upper.resize(p + 2);
  box.lower[0] = std::log(v) - 14.0;
  box.upper[0] = std::log(v) + 14.0;
  box.lower.segment(1, p) = s.array().log() - 7.0;
  box.upper.segment(1, p) = s.array().log() + 7.0;
  box.lower[p + 1] = std::log(v) - 25.0;
  box.upper[p + 1] = std::log(v) + 3.0;
  return box;
}

ThetaBox FlooredThetaBox(const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y, const FitOptions& options) {
  ThetaBox box = DefaultThetaBox(Xt, y);
  const Eigen::Index p = Xt.rows();
  const auto& floors = options.min_length_scales;
  CHECK(floors.empty() || static_cast<Eigen::Index>(floors.size()) == p)
      << "min_length_scales: " << floors.size() << " values for input dimension " << p;
  auto raise = [&box](Eigen::Index i, double floor) {
    if (!(floor > 0.0)) return;
    box.lower[i] = std::max(box.lower[i], std::log(floor));
    box.upper[i] = std::max(box.upper[i], box.lower[i]);
  };
  for (size_t d = 0; d < floors.size(); ++d) raise(1 + static_cast<Eigen::Index>(d), floors[d]);
  raise(p + 1, options.min_noise_variance);
  return box;
}

FitSummary FitExactHyperparameters(KernelType kernel, MeanType mean, const JitterOptions& jitter,
                                   const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y,
                                   const FitOptions& options, const Eigen::VectorXd& theta0) {
  CHECK_EQ(Xt.cols(), y.size());
  // Small problems: restarts in parallel. Large ones: restarts in turn, each evaluation's
  // factorisations on all threads (better balanced when restarts % threads != 0).
  const bool parallel_linear_algebra = options.num_threads > 1 && Xt.cols() >= 600;
  FitOptions fit_options = options;
  if (parallel_linear_algebra) fit_options.num_threads = 1;
  const int linear_algebra_threads = parallel_linear_algebra ? options.num_threads : 1;
  auto make_objective = [&]() -> LmlObjective {
    auto ws = std::make_shared<LmlWorkspace>();
    ws->threads = linear_algebra_threads;
    return [&, ws](const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) {
      return CalcLogMarginalLikelihood(kernel, mean, jitter, Xt, y, theta, gradient, ws.get());
    };
  };
  return MaximizeLogMarginalLikelihood(make_objective,
                                       theta0.size() > 0 ? theta0 : DefaultTheta(Xt, y),
                                       FlooredThetaBox(Xt, y, options), fit_options);
}

FitSummary FitSparseHyperparameters(KernelType kernel, MeanType mean, const JitterOptions& jitter,
                                    const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y,
                                    const Eigen::MatrixXd& Zt, const FitOptions& options,
                                    const Eigen::VectorXd& theta0) {
  CHECK_EQ(Xt.cols(), y.size());
  CHECK_EQ(Xt.rows(), Zt.rows());
  auto make_objective = [&]() -> LmlObjective {
    auto ws = std::make_shared<VfeWorkspace>();
    return [&, ws](const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) {
      return CalcVfeBound(kernel, mean, jitter, Xt, y, Zt, theta, gradient, ws.get());
    };
  };
  return MaximizeLogMarginalLikelihood(make_objective,
                                       theta0.size() > 0 ? theta0 : DefaultTheta(Xt, y),
                                       FlooredThetaBox(Xt, y, options), options);
}

}  // namespace softdob::learning
