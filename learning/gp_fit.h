#ifndef SOFTDOB_LEARNING_GP_FIT_H_
#define SOFTDOB_LEARNING_GP_FIT_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "learning/cholesky.h"
#include "learning/kernels.h"
#include "learning/mean_function.h"

namespace softdob::learning {

// Options of the hyperparameter fit (maximum of the log marginal likelihood, or of the VFE
// bound for the sparse GP) by ceres::GradientProblemSolver, L-BFGS, from several starts.
struct FitOptions {
  int restarts = 3;        // number of starts, >= 1: start 0 is the data-driven default
  uint64_t seed = 1;       // starts 1.. are theta0 + U(-restart_spread, restart_spread)
  double restart_spread = 2.0;  // half-width of the start perturbation, in log units
  int max_iterations = 200;     // L-BFGS iterations per start
  double function_tolerance = 2.2e-9;  // ceres: |d cost| / |cost| (scipy L-BFGS-B's default)
  double gradient_tolerance = 1e-5;  // ceres: max-norm of the gradient (as scikit's pgtol)
  double parameter_tolerance = 1e-10;
  double bound_penalty = 1.0;   // weight of the quadratic penalty outside the theta box
  int num_threads = 1;          // starts (N < 600) or factorisations (N >= 600) in
                                // parallel; results do not depend on it
  bool log_progress = false;    // one glog INFO line per start
  // Floors on the box (issue 19; 0 or empty: none). min_length_scales (p values, 0 for no
  // floor in a dimension): length scales no shorter than what the inputs' own noise lets
  // the data resolve. min_noise_variance: sigma_n^2 no smaller than the targets' known
  // measurement noise. A floor above the box's upper end raises that end to the floor.
  std::vector<double> min_length_scales;
  double min_noise_variance = 0.0;

  bool IsValid(std::string* error) const;
};

// The outcome of one start. usable = false when the start could not be evaluated
// (non-positive-definite even with jitter, non-finite likelihood): it is skipped, not thrown.
struct RestartSummary {
  Eigen::VectorXd initial_theta;
  Eigen::VectorXd theta;  // final point (== initial_theta when unusable)
  double log_marginal_likelihood = -std::numeric_limits<double>::infinity();
  bool usable = false;
  std::string message;  // ceres' termination message or the evaluation error
  int iterations = 0;
  int evaluations = 0;
  double seconds = 0.0;
};

struct FitSummary {
  std::vector<RestartSummary> restarts;
  int best = -1;           // index into restarts, -1 when no start was usable
  Eigen::VectorXd theta;   // best theta (initial theta of start 0 when none was usable)
  double log_marginal_likelihood = -std::numeric_limits<double>::infinity();
  double seconds = 0.0;    // wall time of the whole fit
  bool success() const { return best >= 0; }
  std::string BriefReport() const;
};

// Soft box on theta: the objective adds -bound_penalty * (distance outside the box)^2,
// so bounds are respected without a constrained solver; the reported
// log_marginal_likelihood is the likelihood itself (penalty not included).
struct ThetaBox {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

// The objective of one start: returns the log marginal likelihood at theta and writes its
// gradient; may throw NumericalError (the start is then marked unusable or, inside the
// line search, the point is treated as +infinity cost and the step shortened).
using LmlObjective = std::function<double(const Eigen::VectorXd& theta, Eigen::VectorXd* gradient)>;

// Maximises over theta from options.restarts starts. make_objective is called once per
// worker thread (each gets its own workspace). theta0, box.lower, box.upper: same size.
// Never throws for numerical failures; CHECKs options.IsValid and sizes.
FitSummary MaximizeLogMarginalLikelihood(const std::function<LmlObjective()>& make_objective,
                                         const Eigen::VectorXd& theta0, const ThetaBox& box,
                                         const FitOptions& options);

// Data-driven start and box for one output (theta order of Hyperparameters), with
// s_d the standard deviation of input d and v the variance of y (each replaced by 1 when 0):
//   theta0 = [log v, log s_1..s_p, log(0.01 v)],
//   box: log sigma_f^2 in log v +- 14, log l_d in log s_d +- 7,
//        log sigma_n^2 in [log v - 25, log v + 3].
// Xt: p x n, y: n.
Eigen::VectorXd DefaultTheta(const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y);
ThetaBox DefaultThetaBox(const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y);
// DefaultThetaBox with options' floors applied (the box both fits below use). CHECKs that
// min_length_scales is empty or of size Xt.rows().
ThetaBox FlooredThetaBox(const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y, const FitOptions& options);

// Fits the hyperparameters of one exact output (CalcLogMarginalLikelihood, analytic
// gradient) from theta0 (DefaultTheta when empty; a warm start for refits) within
// DefaultThetaBox. Xt: p x n, y: n. Never throws for
// numerical failures (see FitSummary); CHECKs sizes.
FitSummary FitExactHyperparameters(KernelType kernel, MeanType mean, const JitterOptions& jitter,
                                   const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y,
                                   const FitOptions& options,
                                   const Eigen::VectorXd& theta0 = Eigen::VectorXd());

// Fits the hyperparameters of one sparse output by the VFE bound (CalcVfeBound, analytic
// gradient) for fixed inducing inputs Zt (p x M), from theta0 (DefaultTheta when empty)
// within DefaultThetaBox.
FitSummary FitSparseHyperparameters(KernelType kernel, MeanType mean, const JitterOptions& jitter,
                                    const Eigen::MatrixXd& Xt, const Eigen::VectorXd& y,
                                    const Eigen::MatrixXd& Zt, const FitOptions& options,
                                    const Eigen::VectorXd& theta0 = Eigen::VectorXd());

}  // namespace softdob::learning

#endif  // SOFTDOB_LEARNING_GP_FIT_H_
