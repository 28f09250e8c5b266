#ifndef SOFTDOB_IDENTIFICATION_IDENTIFY_H_
#define SOFTDOB_IDENTIFICATION_IDENTIFY_H_
// Model identification from contact-free logs (issue 6).
//
// 1. Statics (IdentifyStatics): at the rest phases of the logs (ident_log.h), eq. (1) with
//    qd = qdd = 0 and no contact, K q + G(q) - A(q) u = 0, is solved in least squares for
//    the stiffness diagonal and the actuation scale(s) (parametrisation.h), all
//    log-parametrised (positive). Optional robust loss.
// 2. Transients (IdentifyDamping): output error by shooting on the quasi-static model
//    (2), D qd = -K q - G(q) + A(q) u, with K and actuation from step 1 held fixed, gives
//    the damping diagonal: windows after each input-change episode (a ramp is one;
//    transient_window, cut at transient_time_constants), one shooting interval per window
//    by default (multiple shooting with shooting_interval > 0), started from the linear
//    equation-error estimate (residuals.h). Nuisance parameters: one state per node.
// 3. Uncertainty: ceres::Covariance of the log-parameters (statics; for the damping, with
//    nuisance states, the inverse of the Schur complement below, the same matrix), scaled
//    by the residual variance s^2 = sum r^2 / (m - p) over the stage's residuals as fitted
//    (without the robust loss): statics, the whitened output error r = w J_q^-1 f [m] of
//    each rest phase (w = sqrt(samples); the force w f [N] with whiten = false); damping,
//    the output error [m] (and the continuity rows of multiple shooting), p the dampings
//    plus one initial state per shooting chain. No noise level is given, so s^2 estimates
//    it. Mapped to the parameters by the delta method (se(v) = v se(theta)).
//    Identifiability: the eigenvalues of the information matrix of the parameters
//    (nuisance states eliminated by a Schur complement); an eigenvalue below
//    rank_tolerance^2 times the largest marks the parameters in its eigenvector as not
//    identifiable: they get a warning, identifiable = false and a NaN standard error,
//    never a silent value.
// 3b. Standard errors that survive model error (std_error_sandwich): s^2 (J^T J)^-1 above
//    is right only when the residuals are white and the model true. A misfit transient or
//    low-pass filtered posture noise (motion capture's smoothing) correlates the residuals
//    over a window, and a 1000-sample window then carries the information of far fewer
//    independent samples: s^2 (J^T J)^-1 can under-report by a factor of several. The
//    sandwich (Huber-White, cluster-robust) estimator
//        Cov = H^-1 (c sum_g J_g^T r_g r_g^T J_g) H^-1,   H = J^T J (Gauss-Newton),
//    with the nuisance states profiled out (internal/uncertainty.h) and c = G / (G - 1),
//    takes residuals as correlated within a group g and independent between groups: the
//    damping stage's groups are its windows (shooting chains), the statics' its rest
//    phases. It needs no noise model and no s^2; its own relative error is about
//    sqrt(2 / G) for G groups that inform a parameter alike (a handful of windows give a
//    rough figure). Both agree with white residuals and a true model (tested); on new logs
//    with model error the sandwich is the spread (docs/identification.md), printed first.
//    Chosen over a block bootstrap (a refit per resample): one more pass over the Jacobian.
//    With priors, A^-1 B A^-1 with A the posterior information and B the meat / s^4
//    (identify.cc RobustCovariance); from the loss-corrected J and r with a robust loss.
// 4. Consistency (check_consistency; CheckConsistency): the data split into groups, each
//    log its own group when there are several, else the log cut in two at the input change
//    nearest its middle; each group refitted alone (statics from the initial model; the
//    damping on the whole data's statics, so that its comparison is conditional on the same
//    K, as its standard errors are). Per parameter, with x_g = ln v_g and s_g its standard
//    error (the larger of the group's classic and sandwich ones), the homogeneity statistic
//        Q = sum_g (x_g - m)^2 / s_g^2,  m = sum_g (x_g / s_g^2) / sum_g (1 / s_g^2),
//    chi-square with G - 1 dof when the groups agree, is compared with its quantile at the
//    two-sided 3-sigma level (p = 0.0027; 9.0 for two groups, i.e.
//    |x_1 - x_2| > 3 sqrt(s_1^2 + s_2^2)). A parameter above it is flagged with a warning:
//    its estimate depends on which data it comes from far beyond its errors (model error,
//    or the arm changed between the logs), and neither standard error describes it.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "identification/ident_log.h"
#include "identification/parametrisation.h"
#include "identification/priors.h"
#include "problems/robot_model.h"

namespace softdob {

struct IdentificationOptions {
  StiffnessParametrisation stiffness = StiffnessParametrisation::kPerCoordinate;
  ActuationParametrisation actuation = ActuationParametrisation::kFixed;
  RestDetectorOptions rest;
  // Robust loss on the statics residual blocks (ceres::HuberLoss / CauchyLoss): "none",
  // "huber" or "cauchy". Its scale a is compared with the norm of a rest phase's residual
  // (whiten below): |r| = w |J_q^-1 f| [m] with w = sqrt(samples in the phase), so the loss
  // is quadratic up to a posture error of a / w (1e-2: 1 mm for a phase of 100 samples);
  // with whiten = false, |r| = w |f| [N].
  std::string loss = "none";
  double loss_scale = 1e-2;   // a [m] (with whiten; [N] without), > 0
  // Statics residual J_q(theta)^-1 f [m], the first-order output error (residuals.h),
  // instead of the force f [N].
  bool whiten = true;
  bool transients = true;     // also identify the damping
  // Damping stage: only the first transient_window seconds after each input-change
  // episode (after its last change; a ramp is one episode) and after the log's start are
  // fitted, each window a shooting chain of its own; <= 0: whole logs.
  double transient_window = 3.0;
  // ... and at most this many of the slowest time constants D_ii / K_ii (of the
  // equation-error estimate) after the last change; 0: no such cut. A first-order step
  // response's sensitivity to its time constant is (t / tau) e^(-t / tau), so the samples
  // after n tau carry a fraction int_n^inf x^2 e^(-2x) dx / (1/4) of the information about
  // it: 0.3 % after 5 tau, 2e-5 after 8 tau.
  double transient_time_constants = 5.0;
  // Samples per shooting interval; 0 (default): one interval per window, i.e. single
  // shooting of each window from its own estimated initial state. Model (2) is strongly
  // stable (time constants D/K ~ 0.1 s on the paper's arm), so windows of a few seconds
  // are well conditioned for single shooting, while the penalised continuity of multiple
  // shooting (continuity_weight) made Gauss-Newton crawl: 44 iterations instead of 2 to
  // the same cost on 60 s of the arm (benchmarks/identification). Use intervals for long
  // windows of a weakly damped arm.
  int shooting_interval = 0;
  // Damping stage on the full model (1), state (q, qd), instead of the quasi-static model
  // (2) (residuals.h FullShootingResidual): for arms whose inertia matters. The windows then
  // also last up to transient_time_constants of the full model's slowest decay. Either way
  // the two models' modes are compared at the start values (identify.cc), and a warning
  // says when the other model would be the better choice.
  bool full_dynamics = false;
  // How the full model's shooting intervals are integrated (full_dynamics; model (2) is
  // always RK4): kAuto (default) picks RK4 or the L-stable SDIRK2 (identification/internal/
  // shooting_sdirk.h) by cost, from the eigenvalues lambda of the rate's state Jacobian at
  // the first and last sample of every window, h the longest sample interval:
  //   RK4 needs n_rk4 = ceil(h max|lambda| / (1/4)) steps per sample (stability and a
  //     ~z^4 / 120 relative error at z = h_sub |lambda|; at most 1000);
  //   SDIRK2 needs n_sd = ceil(h max|lambda_s| / (1/4)) over the modes that survive a
  //     sample, |Re lambda_s| h <= 1 (it is stable at any step; its relative error in a
  //     mode's decay rate is ~0.04 z^2, 0.25 % at z = 1/4; a mode that decays by more than
  //     e per sample is damped by L-stability, its error bounded by ~0.2 of its share of
  //     the response in the sample after an input change, and the fast inertial modes'
  //     share is ~lambda_slow / lambda_fast);
  // and SDIRK2 is chosen when kSdirkCostPerStep n_sd < 4 n_rk4 (costs in rate evaluations
  // per sample: RK4 4 per step; an SDIRK2 step, two Newton-solved stages with the held
  // Jacobian, measured about kSdirkCostPerStep when it was set, now about half of it, which
  // leaves RK4 the arms near the boundary; identify.cc). So stiff arms (the paper's:
  // fastest mode ~4e4 1/s, 1000 RK4 steps at 100 Hz) get SDIRK2 with a few steps, an arm
  // without fast modes keeps RK4. With substeps > 0 and kAuto: RK4 with that many steps.
  enum class Integrator { kAuto, kRk4, kSdirk2 };
  Integrator integrator = Integrator::kAuto;
  // Steps per sample interval of the damping fit, >= 1, or 0 (default): chosen as above
  // (RK4 on model (2): the fewest that keep h_sub |lambda| <= 1/4 for the rate's fastest
  // eigenvalue; 1 on the paper's arm at 100 Hz).
  int substeps = 0;
  double continuity_weight = 1e3;  // continuity residual weight (dimensionless)
  // Shooting Jacobians: the rate's state Jacobian re-evaluated every this many sample
  // intervals and held in between (residuals.h; the full model's SDIRK2 holds its costly
  // parts and re-assembles it at every stage, shooting_sdirk.h), or 0: exact forward
  // sensitivities (one Jet pass per RK4 stage; 80x the passes at 2 substeps). >= 0.
  int sensitivity_refresh = 10;
  double rank_tolerance = 1e-7;    // relative singular-value threshold (see above)
  int max_iterations = 200;
  // Relative cost change at which a stage stops. On noisy logs Gauss-Newton converges
  // linearly (non-zero residual; ~0.15 per iteration on the arm), and at 1e-8 the last
  // step changes log D by < 1e-3, far below its standard error; noise-free fits converge
  // quadratically and stop on the parameter tolerance instead.
  double function_tolerance = 1e-8;
  int num_threads = 1;
  // Ceres' per-iteration progress on stdout (Solver::Options::minimizer_progress_to_stdout)
  // and its warnings; false (default): Solver::Options::logging_type = SILENT.
  bool verbose = false;
  // Identify: also run CheckConsistency (4 above; about doubles the time).
  bool check_consistency = false;
  // Optional log-normal priors (priors.h; none by default). A stage with priors is solved
  // twice: on the data alone (its residual variance s^2 and the identifiability test
  // come from this fit, so "not identifiable" still means "by these logs"), then with
  // ceres::NormalPrior residuals s (theta - ln(prior value)) / sd added, which makes the
  // cost s^2 times the negative log posterior; the reported value is the posterior mode
  // and the standard error from the posterior information (s^2 (J^T J)^-1 with the prior
  // rows). A parameter the logs do not determine then takes its prior's value and
  // standard error, with a warning that says so.
  Priors priors;
  // Returns "" when valid, else what is wrong.
  std::string Validate() const;
};

struct ParameterEstimate {
  std::string name;
  std::string unit;
  double initial = 0;
  double value = 0;
  double std_error = 0;  // NaN when not identifiable (and no prior) or the covariance failed
  // The sandwich standard error (3b above): NaN when not identifiable (and no prior) or
  // the stage has fewer than two groups of residual blocks.
  double std_error_sandwich = 0;
  bool identifiable = true;  // by the logs alone
  double prior_value = 0;    // the prior's value, or 0 without a prior
  double prior_sd = 0;       // its sd of ln(value), 0 without a prior
  // Consistency (4 above): per group the value and the standard error used (empty when not
  // checked), Q and its threshold (NaN when not checked), and whether Q exceeds it.
  std::vector<double> group_values, group_std_errors;
  double consistency_statistic = std::numeric_limits<double>::quiet_NaN();
  double consistency_threshold = std::numeric_limits<double>::quiet_NaN();
  bool inconsistent = false;
};

struct StageReport {
  std::string name;          // "statics" or "damping"
  int residuals = 0;
  double rms_before = 0;     // RMS of the residuals (statics: [N] unweighted, before
                             // whitening; damping: output error [m] at the initial
                             // model's damping, NaN when its transients diverge)
  double rms_after = 0;
  int iterations = 0;
  int rejected_steps = 0;    // of the iterations, trial steps Ceres rejected (a cost
                             // increase, or a failed evaluation: a diverging transient)
  double seconds = 0;
  std::string termination;   // Ceres' message
  bool converged = false;
  double min_relative_singular_value = 0;  // sqrt(lambda_min / lambda_max) of the information
  int rk4_substeps = 0;      // damping: RK4 steps per sample interval used (0: SDIRK2)
  std::string integrator;    // damping: "rk4" or "sdirk2"
  int substeps = 0;          // damping: steps per sample interval of that integrator
  int sandwich_groups = 0;   // independent groups of the sandwich: rest phases / windows
};

struct IdentificationResult {
  Model model;  // the identified model (initial model with the identified values)
  std::vector<ParameterEstimate> parameters;  // statics first, then damping
  Eigen::MatrixXd correlation;  // parameters.size()^2, within a stage; NaN where unknown
  std::vector<StageReport> stages;
  std::vector<RestPhase> rest_phases;
  std::vector<std::string> warnings;
  double seconds = 0;
  std::string consistency_groups;  // what the groups were ("" when not checked)
  double consistency_seconds = 0;
};

// Step 1. Throws InputError (file = the first log's name) when no rest phase is detected,
// or fewer rest residuals than parameters. CHECKs options.Validate() and log sizes.
IdentificationResult IdentifyStatics(const Model& initial, const std::vector<IdentLog>& logs,
                                     const IdentificationOptions& options);

// Step 2 on `model` (its K and actuation fixed): appends the damping parameters and
// stage to *result and writes D into result->model. Logs shorter than 2 samples are
// skipped with a warning.
void IdentifyDamping(const std::vector<IdentLog>& logs, const IdentificationOptions& options,
                     IdentificationResult* result);

// Step 4 on a result of steps 1 (and 2): refits each group of `logs` (fewer than two
// groups: nothing to compare, a warning), fills the parameters' consistency fields and
// adds a warning per flagged parameter. A group whose statics cannot be fitted alone (no
// rest phase in it, too few residuals) is left out of the statics comparison with a
// warning.
void CheckConsistency(const Model& initial, const std::vector<IdentLog>& logs,
                      const IdentificationOptions& options, IdentificationResult* result);

// Steps 1, (when options.transients) 2 and (when options.check_consistency) 4.
IdentificationResult Identify(const Model& initial, const std::vector<IdentLog>& logs,
                              const IdentificationOptions& options);

// summary.json text: parameters (value, std_error, initial, unit, identifiable),
// correlation, stages (RMS before/after, iterations, time), rest phases, warnings.
std::string FormatSummaryJson(const IdentificationResult& result,
                              const IdentificationOptions& options);

}  // namespace softdob

#endif  // SOFTDOB_IDENTIFICATION_IDENTIFY_H_
