#include "identification/identify.h"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>
#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <nlohmann/json.hpp>
#include <sstream>

#include "identification/internal/residuals.h"
#include "identification/internal/uncertainty.h"
#include "problems/dynamics.h"
#include "problems/errors.h"

namespace softdob {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Uncertainty {
  Eigen::MatrixXd cov;            // np x np, of theta, scaled by sigma2 (NaN rows if unknown)
  Eigen::MatrixXd robust_cov;     // np x np, the sandwich (RobustCovariance); NaN if unknown
  std::vector<bool> identifiable;  // np
  double min_relative_singular_value = 0;
};

using internal::kEvaluationFailed;

// Identifiability from the spectrum of the information of the interest blocks, with the
// nuisance blocks eliminated (`s`: internal::CalcInformationAndMeat of the data residual
// blocks at the current parameters), and ceres::Covariance for the covariance when every
// parameter is identifiable.
Uncertainty Analyze(ceres::Problem* problem, const std::vector<double*>& interest,
                    const std::vector<int>& sizes, const std::vector<double*>& nuisance,
                    const Eigen::MatrixXd& s, const std::vector<std::string>& names,
                    double sigma2, double rank_tol, std::vector<std::string>* warnings,
                    const std::vector<bool>& has_prior = {}) {
  int np = 0;
  for (int s : sizes) np += s;
  CHECK_EQ(static_cast<int>(names.size()), np);
  Uncertainty out;
  out.identifiable.assign(np, true);
  out.cov = Eigen::MatrixXd::Constant(np, np, kNaN);
  CHECK_EQ(s.rows(), np);
  const int ns = static_cast<int>(nuisance.size());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s);
  const Eigen::VectorXd lambda = eig.eigenvalues().cwiseMax(0.0);
  const double lmax = lambda.maxCoeff();
  out.min_relative_singular_value = lmax > 0 ? std::sqrt(lambda.minCoeff() / lmax) : 0.0;
  bool all_ok = lmax > 0;
  for (int e = 0; e < np; ++e) {
    if (lmax > 0 && lambda[e] > rank_tol * rank_tol * lmax) continue;
    all_ok = false;
    std::ostringstream w;
    w << "not identifiable from these logs (rank-deficient Jacobian, relative singular value "
      << (lmax > 0 ? std::sqrt(lambda[e] / lmax) : 0.0) << "): ";
    bool first = true;
    bool all_priors = !has_prior.empty();
    for (int i = 0; i < np; ++i) {
      if (std::abs(eig.eigenvectors()(i, e)) > 0.1) {
        out.identifiable[i] = false;
        w << (first ? "" : ", ") << names[i];
        first = false;
        if (!has_prior.empty() && !has_prior[i]) all_priors = false;
      }
    }
    if (all_priors) {
      w << "; its value and standard error come from its prior";
    } else {
      w << "; its value is the initial one or arbitrary: excite it, give it a prior, or fix "
           "or share it";
    }
    warnings->push_back(w.str());
  }
  if (all_ok && ns > 0) {
    // With nuisance blocks, the covariance of the interest parameters is the inverse of
    // the Schur complement just formed (the marginal of (J^T J)^-1): what
    // ceres::Covariance would return, without its second Jacobian and sparse QR of the
    // whole problem (most of the damping stage's analysis time). Checked by the seeded
    // Monte Carlo of identification_test (Recovery.NoisyDampingMonteCarlo).
    out.cov = s.inverse();
  } else if (all_ok) {
    ceres::Covariance::Options co;
    co.algorithm_type = ns > 0 ? ceres::SPARSE_QR : ceres::DENSE_SVD;
    co.min_reciprocal_condition_number = rank_tol * rank_tol;
    co.apply_loss_function = true;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (size_t a = 0; a < interest.size(); ++a) {
      for (size_t b = a; b < interest.size(); ++b) pairs.emplace_back(interest[a], interest[b]);
    }
    if (covariance.Compute(pairs, problem)) {
      int oa = 0;
      for (size_t a = 0; a < interest.size(); ++a) {
        int ob = 0;
        for (size_t b = 0; b < interest.size(); ++b) {
          Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> blk(sizes[a],
                                                                                     sizes[b]);
          covariance.GetCovarianceBlock(interest[a], interest[b], blk.data());
          out.cov.block(oa, ob, sizes[a], sizes[b]) = blk;
          ob += sizes[b];
        }
        oa += sizes[a];
      }
    } else {
      warnings->push_back(
          "ceres::Covariance failed (rank-deficient or ill-conditioned): covariance from the "
          "Schur-complement information instead");
      out.cov = s.inverse();
    }
  } else {
    // Pseudo-inverse on the identifiable subspace; NaN for the flagged parameters.
    Eigen::MatrixXd pinv = Eigen::MatrixXd::Zero(np, np);
    for (int e = 0; e < np; ++e) {
      if (lambda[e] > rank_tol * rank_tol * lmax) {
        pinv += eig.eigenvectors().col(e) * eig.eigenvectors().col(e).transpose() / lambda[e];
      }
    }
    out.cov = pinv;
    for (int i = 0; i < np; ++i) {
      if (!out.identifiable[i]) {
        out.cov.row(i).setConstant(kNaN);
        out.cov.col(i).setConstant(kNaN);
      }
    }
  }
  out.cov *= sigma2;
  return out;
}

ceres::LossFunction* MakeLoss(const IdentificationOptions& o) {
  if (o.loss == "huber") return new ceres::HuberLoss(o.loss_scale);
  if (o.loss == "cauchy") return new ceres::CauchyLoss(o.loss_scale);
  return nullptr;
}

// Residuals of all blocks without loss, in the problem's residual-block order.
Eigen::VectorXd EvalResiduals(ceres::Problem* problem,
                              const std::vector<ceres::ResidualBlockId>& blocks) {
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = blocks;
  eo.apply_loss_function = false;
  std::vector<double> r;
  if (!problem->Evaluate(eo, nullptr, &r, nullptr, nullptr)) {
    throw InputError("", 0, "", kEvaluationFailed);
  }
  return Eigen::Map<Eigen::VectorXd>(r.data(), r.size());
}

void AppendCorrelation(const Eigen::MatrixXd& cov, IdentificationResult* result) {
  const int n0 = static_cast<int>(result->correlation.rows());
  const int n = static_cast<int>(cov.rows());
  Eigen::MatrixXd c = Eigen::MatrixXd::Constant(n0 + n, n0 + n, kNaN);
  c.topLeftCorner(n0, n0) = result->correlation;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      c(n0 + a, n0 + b) = cov(a, b) / std::sqrt(cov(a, a) * cov(b, b));
    }
  }
  result->correlation = c;
}

// Both stages' Gauss-Newton settings (Levenberg-Marquardt; the sparse one on Eigen's
// sparse Cholesky: the damping stage's nuisance states make J^T J block-sparse).
ceres::Solver::Options MakeSolverOptions(const IdentificationOptions& options,
                                         ceres::LinearSolverType linear_solver) {
  ceres::Solver::Options so;
  so.linear_solver_type = linear_solver;
  so.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = 1e-16;
  so.parameter_tolerance = 1e-14;
  so.num_threads = options.num_threads;
  // Quiet unless verbose: SILENT also drops Ceres' "Step failed to evaluate" warning for a
  // rejected trial step (a cost function returning false, residuals.h), which is routine
  // here: a Gauss-Newton step to a too-small damping makes a simulated transient diverge.
  so.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.minimizer_progress_to_stdout = options.verbose;
  return so;
}

void FillSolverReport(const ceres::Solver::Summary& s, StageReport* st) {
  st->iterations = static_cast<int>(s.iterations.size()) - 1;
  st->rejected_steps = s.num_unsuccessful_steps;
  st->termination = s.message;
  st->converged = s.termination_type == ceres::CONVERGENCE;
}

// The second solve of a stage with priors (identify.h): from the data-only fit; the
// stage reports both solves' iterations and the second's termination.
void SolveWithPriors(const ceres::Solver::Options& so, ceres::Problem* problem,
                     StageReport* stage) {
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
  const int before = stage->iterations, rejected_before = stage->rejected_steps;
  FillSolverReport(summary, stage);
  stage->iterations += before;
  stage->rejected_steps += rejected_before;
}

// Priors of one parameter block: per parameter the prior (sd = 0: none) and its mean in
// theta, theta_initial + ln(prior value / initial value) (theta is ln(value) or ln(scale)).
struct BlockPriors {
  std::vector<ParameterPrior> prior;
  Eigen::VectorXd theta_mean;
  std::vector<bool> has;
  bool any() const { return std::find(has.begin(), has.end(), true) != has.end(); }
};

BlockPriors MakeBlockPriors(const Priors& priors, const std::vector<std::string>& names,
                            const std::vector<double>& initial_values,
                            const Eigen::VectorXd& theta_initial) {
  BlockPriors b;
  const int n = static_cast<int>(names.size());
  b.theta_mean = theta_initial;
  for (int i = 0; i < n; ++i) {
    b.prior.push_back(FindPrior(priors, names[i], initial_values[i]));
    b.has.push_back(b.prior[i].sd > 0);
    b.theta_mean[i] = theta_initial[i] + std::log(b.prior[i].value / initial_values[i]);
  }
  return b;
}

// Adds s (theta - theta_mean) / sd for the parameters of `block` (offset `first` in
// `bp`, `n` of them) that have a prior, as one ceres::NormalPrior.
void AddPriorBlock(ceres::Problem* problem, double* block, int first, int n,
                   const BlockPriors& bp, double s) {
  int rows = 0;
  for (int i = 0; i < n; ++i) rows += bp.has[first + i];
  if (rows == 0) return;
  ceres::Matrix a = ceres::Matrix::Zero(rows, n);
  int r = 0;
  for (int i = 0; i < n; ++i) {
    if (bp.has[first + i]) a(r++, i) = s / bp.prior[first + i].sd;
  }
  problem->AddResidualBlock(new ceres::NormalPrior(a, Eigen::VectorXd(bp.theta_mean.segment(first, n))),
                            nullptr, block);
}

// Above this relative distance between a mode of the quasi-static model (2) and the
// nearest mode of the full model (1), model (2) is reported as inadequate for the damping
// fit (for one coordinate m x'' + d x' + k x = 0 the distance is ~1 / (4 zeta^2), the
// bias of the damping model (2) would give: 3 % at zeta ~ 2.9).
constexpr double kMaxQuasiStaticMismatch = 0.03;

// (q_k, qd_k) of a log, qd by central differences (one-sided at the ends): the start of a
// full-model shooting node.
Eigen::VectorXd FullState(const IdentLog& log, int k) {
  const int nq = static_cast<int>(log.q.cols()), n = log.samples();
  const int a = std::max(0, k - 1), b = std::min(n - 1, k + 1);
  Eigen::VectorXd x(2 * nq);
  x.head(nq) = log.q.row(k).transpose();
  x.tail(nq) = b > a ? Eigen::VectorXd((log.q.row(b) - log.q.row(a)).transpose() / (log.t[b] - log.t[a]))
                     : Eigen::VectorXd::Zero(nq);
  return x;
}

// Residual variance floor (a noise-free fit has s^2 ~ 0): 1e-30 ([m^2] or [N^2]),
// round-off level.
constexpr double kVarianceFloor = 1e-30;

// Posterior covariance of theta with priors: `info` is the data information (Schur
// complement of J^T J of the data residuals, at the posterior mode) and sigma2 the data
// residual variance. The parameters the data determine get the inverse of info / s^2 +
// diag(1 / sd^2) over them (prior terms where they have one); a parameter flagged as not
// determined gets its prior's variance sd^2 and no correlation (the data add nothing
// along its flat direction, by the flag's definition; taking the flat direction's data
// information as exactly zero is also what keeps this well conditioned: in a noise-free
// fit info / s^2 is ~1e20 times the prior's information), or NaN without a prior.
Eigen::MatrixXd PosteriorCovariance(const Eigen::MatrixXd& info, double sigma2,
                                    const std::vector<bool>& identifiable,
                                    const BlockPriors& bp) {
  const int n = static_cast<int>(info.rows());
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
  std::vector<int> det;
  for (int i = 0; i < n; ++i) {
    if (identifiable[i]) det.push_back(i);
  }
  const int nd = static_cast<int>(det.size());
  Eigen::MatrixXd p(nd, nd);
  for (int a = 0; a < nd; ++a) {
    for (int b = 0; b < nd; ++b) p(a, b) = info(det[a], det[b]) / std::max(sigma2, kVarianceFloor);
    if (bp.has[det[a]]) p(a, a) += 1.0 / (bp.prior[det[a]].sd * bp.prior[det[a]].sd);
  }
  const Eigen::MatrixXd pinv = p.ldlt().solve(Eigen::MatrixXd::Identity(nd, nd));
  for (int a = 0; a < nd; ++a) {
    for (int b = 0; b < nd; ++b) cov(det[a], det[b]) = pinv(a, b);
  }
  for (int i = 0; i < n; ++i) {
    if (identifiable[i]) continue;
    if (bp.has[i]) {
      cov(i, i) = bp.prior[i].sd * bp.prior[i].sd;
    } else {
      cov.row(i).setConstant(kNaN);
      cov.col(i).setConstant(kNaN);
    }
  }
  return cov;
}

// Sandwich covariance of theta (identify.h, 3b) from the information S and meat M of the
// data residual blocks at the final estimate (internal/uncertainty.h): over the
// identifiable parameters A^-1 B A^-1 with A = S / s^2 + diag(1 / sd^2) (the prior terms
// where there are priors, as in PosteriorCovariance) and B = M / s^4; without priors that
// is S^-1 M S^-1, whatever s^2. A parameter flagged as not determined gets its prior's
// variance, or NaN without a prior; every entry is NaN when the meat is (fewer than two
// groups).
Eigen::MatrixXd RobustCovariance(const internal::InformationAndMeat& im, double sigma2,
                                 const std::vector<bool>& identifiable, const BlockPriors& bp) {
  const int n = static_cast<int>(im.information.rows());
  Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(n, n, kNaN);
  if (!im.meat.allFinite()) return cov;
  std::vector<int> det;
  for (int i = 0; i < n; ++i) {
    if (identifiable[i]) det.push_back(i);
  }
  const int nd = static_cast<int>(det.size());
  const double s2 = std::max(sigma2, kVarianceFloor);
  Eigen::MatrixXd a(nd, nd), b(nd, nd);
  for (int r = 0; r < nd; ++r) {
    for (int c = 0; c < nd; ++c) {
      a(r, c) = im.information(det[r], det[c]) / s2;
      b(r, c) = im.meat(det[r], det[c]) / (s2 * s2);
    }
    if (bp.has[det[r]]) a(r, r) += 1.0 / (bp.prior[det[r]].sd * bp.prior[det[r]].sd);
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
  const Eigen::MatrixXd a_inv_b = ldlt.solve(b);
  const Eigen::MatrixXd sandwich = ldlt.solve(Eigen::MatrixXd(a_inv_b.transpose()));
  for (int r = 0; r < nd; ++r) {
    for (int c = 0; c < nd; ++c) cov(det[r], det[c]) = 0.5 * (sandwich(r, c) + sandwich(c, r));
  }
  for (int i = 0; i < n; ++i) {
    if (!identifiable[i] && bp.has[i]) cov(i, i) = bp.prior[i].sd * bp.prior[i].sd;
  }
  return cov;
}

}  // namespace

std::string IdentificationOptions::Validate() const {
  const std::string r = rest.Validate();
  if (!r.empty()) return r;
  if (loss != "none" && loss != "huber" && loss != "cauchy") {
    return "loss must be none, huber or cauchy, got '" + loss + "'";
  }
  if (!(loss_scale > 0)) return "loss_scale must be > 0 [m] ([N] without whiten)";
  if (shooting_interval < 0) return "shooting_interval must be >= 0 samples (0: whole windows)";
  if (substeps < 0) return "substeps must be >= 0 (0: chosen from the time constants)";
  if (!(continuity_weight > 0)) return "continuity_weight must be > 0";
  if (!(rank_tolerance > 0 && rank_tolerance < 1)) return "rank_tolerance must be in (0, 1)";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (num_threads < 1) return "num_threads must be >= 1";
  if (sensitivity_refresh < 0) return "sensitivity_refresh must be >= 0 samples (0: exact)";
  if (integrator == Integrator::kSdirk2 && !full_dynamics) {
    return "integrator sdirk2 is for the full model (full_dynamics)";
  }
  if (!(transient_time_constants >= 0)) {
    return "transient_time_constants must be >= 0 (0: no cut)";
  }
  return "";
}

namespace {

// --- Statics stage (IdentifyStatics), its steps in order --------------------------------

// The rest phases of every log into result->rest_phases (a warning for a log without one),
// the logs CHECKed against the model. Throws InputError when no log has a rest phase.
void DetectAllRestPhases(const Model& initial, const std::vector<IdentLog>& logs,
                         const RestDetectorOptions& rest, IdentificationResult* result) {
  for (size_t l = 0; l < logs.size(); ++l) {
    CheckIdentLog(logs[l]);
    CHECK_EQ(logs[l].q.cols(), initial.nq()) << logs[l].name;
    CHECK_EQ(logs[l].u.cols(), initial.nu()) << logs[l].name;
    const auto phases = DetectRestPhases(logs[l], static_cast<int>(l), rest);
    if (phases.empty()) {
      result->warnings.push_back(logs[l].name + ": no rest phase detected");
    }
    result->rest_phases.insert(result->rest_phases.end(), phases.begin(), phases.end());
  }
  if (result->rest_phases.empty()) {
    std::ostringstream s;
    s << "no rest phase detected in " << logs.size()
      << " log(s): a rest phase needs the input held constant and every q within "
      << rest.q_threshold << " m for at least " << rest.dwell
      << " s; hold the inputs longer than the settling time or raise the threshold";
    throw InputError(logs[0].name, 0, "", s.str());
  }
}

// The statics parametrisation (its note as a warning), after checking that every prior
// names a parameter of this identification (statics or damping).
ParameterMap MakeCheckedParameterMap(const Model& initial, const IdentificationOptions& options,
                                     std::vector<std::string>* warnings) {
  std::string note;
  ParameterMap map = MakeParameterMap(initial, options.stiffness, options.actuation, &note);
  if (!note.empty()) warnings->push_back(note);
  std::vector<std::string> all = map.k_names;
  all.insert(all.end(), map.a_names.begin(), map.a_names.end());
  all.insert(all.end(), map.d_names.begin(), map.d_names.end());
  CheckPriorNames(options.priors, all);
  return map;
}

// Throws InputError (file = the first log's name) unless the m rest residuals outnumber
// the np parameters.
void CheckEnoughRestResiduals(int m, int np, size_t phases, const std::string& file) {
  if (m > np) return;
  std::ostringstream s;
  s << "too few rest phases: " << phases << " phase(s) give " << m << " residuals for " << np
    << " parameters; hold more distinct inputs";
  throw InputError(file, 0, "", s.str());
}

// Unexcited coordinates (a data-level hint; the rank test of Analyze decides).
void WarnUnexcitedCoordinates(const std::vector<RestPhase>& phases, int nq, double q_threshold,
                              std::vector<std::string>* warnings) {
  for (int i = 0; i < nq; ++i) {
    double qmax = 0;
    for (const auto& p : phases) qmax = std::max(qmax, std::abs(p.q[i]));
    if (qmax <= q_threshold) {
      std::ostringstream w;
      w << "coordinate q" << i << " is not excited in any rest phase (max |q" << i
        << "| = " << qmax << " m)";
      warnings->push_back(w.str());
    }
  }
}

// The statics fit: its parameter blocks (theta_k log-stiffness, theta_a log-actuation
// scales; stable addresses for the problem), the rest residuals, and the parameters'
// names and initial values (DescribeStaticsParameters).
struct StaticsFit {
  StaticsFit(const Model& initial_model, const ParameterMap& parameter_map)
      : initial(initial_model),
        map(parameter_map),
        theta_k(InitialLogStiffness(initial_model, parameter_map)),
        theta_a(Eigen::VectorXd::Zero(parameter_map.num_a())),
        theta_k0(theta_k) {}
  int np() const { return map.num_k() + map.num_a(); }

  const Model& initial;
  const ParameterMap& map;
  Eigen::VectorXd theta_k, theta_a;
  const Eigen::VectorXd theta_k0;
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> blocks;
  std::vector<std::string> names;     // np: stiffness, then actuation
  std::vector<double*> interest;      // theta_k (and theta_a when num_a > 0)
  std::vector<int> sizes;             // of the interest blocks
  std::vector<double> initial_values;  // np, in the parameters' units
  Eigen::VectorXd theta0;             // np, theta at the initial values
};

// Unwhitened, unweighted residual RMS [N] at the fit's (theta_k, theta_a).
double RestForceRms(const StaticsFit& fit, const std::vector<RestPhase>& phases) {
  const int nq = fit.initial.nq();
  const int m = nq * static_cast<int>(phases.size());
  double ss = 0;
  for (const auto& p : phases) {
    const StaticRestResidual f(fit.initial, fit.map, p.q, p.u, 1.0);
    Eigen::VectorXd r(nq);
    const double* params[] = {fit.theta_k.data(), fit.theta_a.data()};
    f(params, r.data());
    ss += r.squaredNorm();
  }
  return std::sqrt(ss / m);
}

// One residual block per rest phase, weighted by sqrt(samples), whitened per
// options.whiten, under the robust loss of options.loss.
void AddRestResiduals(const std::vector<RestPhase>& phases, const IdentificationOptions& options,
                      StaticsFit* fit) {
  for (const auto& p : phases) {
    const double w = std::sqrt(static_cast<double>(p.samples()));
    ceres::CostFunction* f =
        StaticRestResidual::Create(fit->initial, fit->map, p.q, p.u, w, options.whiten);
    std::vector<double*> params = {fit->theta_k.data()};
    if (fit->map.num_a() > 0) params.push_back(fit->theta_a.data());
    fit->blocks.push_back(fit->problem.AddResidualBlock(f, MakeLoss(options), params));
  }
}

// Names, interest blocks and their sizes, and the initial values in the parameters' units
// with theta there.
void DescribeStaticsParameters(StaticsFit* fit) {
  const ParameterMap& map = fit->map;
  const Model& initial = fit->initial;
  const int np = fit->np();
  fit->names = map.k_names;
  fit->names.insert(fit->names.end(), map.a_names.begin(), map.a_names.end());
  fit->interest = {fit->theta_k.data()};
  fit->sizes = {map.num_k()};
  if (map.num_a() > 0) {
    fit->interest.push_back(fit->theta_a.data());
    fit->sizes.push_back(map.num_a());
  }
  fit->initial_values.resize(np);
  fit->theta0.resize(np);
  for (int i = 0; i < np; ++i) {
    if (i < map.num_k()) {
      fit->initial_values[i] = std::exp(fit->theta_k0[i]);
      fit->theta0[i] = fit->theta_k0[i];
    } else {
      const int a = i - map.num_k();
      fit->initial_values[i] = map.num_a() == 1 ? initial.chamber_moment_slope
                               : initial.chamber_gain.empty() ? 1.0
                                                              : initial.chamber_gain[a];
      fit->theta0[i] = 0;
    }
  }
}

// The second solve with the priors (identify.h), from the data-only fit: parameters the
// data do not determine start at their prior's value (the data-only fit leaves them
// anywhere); the caller then computes the posterior covariance.
void RefitStaticsWithPriors(const ceres::Solver::Options& so, double sigma2,
                            const BlockPriors& bp, const std::vector<bool>& identifiable,
                            StaticsFit* fit, StageReport* stage) {
  const int nk = fit->map.num_k(), na = fit->map.num_a();
  for (int i = 0; i < fit->np(); ++i) {
    if (identifiable[i] || !bp.has[i]) continue;
    (i < nk ? fit->theta_k[i] : fit->theta_a[i - nk]) = bp.theta_mean[i];
  }
  const double s = std::sqrt(std::max(sigma2, kVarianceFloor));
  AddPriorBlock(&fit->problem, fit->theta_k.data(), 0, nk, bp, s);
  if (na > 0) AddPriorBlock(&fit->problem, fit->theta_a.data(), nk, na, bp, s);
  SolveWithPriors(so, &fit->problem, stage);
}

// The statics parameters' estimates, standard errors by the delta method.
void AppendStaticsEstimates(const StaticsFit& fit, const BlockPriors& bp, const Uncertainty& unc,
                            IdentificationResult* result) {
  const ParameterMap& map = fit.map;
  for (int i = 0; i < fit.np(); ++i) {
    ParameterEstimate e;
    e.name = fit.names[i];
    e.identifiable = unc.identifiable[i];
    e.initial = fit.initial_values[i];
    if (i < map.num_k()) {
      e.unit = "N/m";
      e.value = std::exp(fit.theta_k[i]);
    } else {
      e.unit = map.num_a() == 1 ? "N m/Pa" : "1";
      e.value = e.initial * std::exp(fit.theta_a[i - map.num_k()]);
    }
    if (bp.has[i]) {
      e.prior_value = bp.prior[i].value;
      e.prior_sd = bp.prior[i].sd;
    }
    // Delta method: se(v) = v se(ln v)
    e.std_error = e.identifiable || bp.has[i] ? e.value * std::sqrt(unc.cov(i, i)) : kNaN;
    e.std_error_sandwich = e.value * std::sqrt(unc.robust_cov(i, i));
    result->parameters.push_back(e);
  }
}

}  // namespace

IdentificationResult IdentifyStatics(const Model& initial, const std::vector<IdentLog>& logs,
                                     const IdentificationOptions& options) {
  const std::string invalid = options.Validate();
  CHECK(invalid.empty()) << invalid;
  CHECK(!logs.empty()) << "IdentifyStatics: no logs";
  const auto t0 = std::chrono::steady_clock::now();
  IdentificationResult result;
  DetectAllRestPhases(initial, logs, options.rest, &result);
  const ParameterMap map = MakeCheckedParameterMap(initial, options, &result.warnings);
  const int nq = initial.nq();
  const int np = map.num_k() + map.num_a();
  const int m = nq * static_cast<int>(result.rest_phases.size());
  CheckEnoughRestResiduals(m, np, result.rest_phases.size(), logs[0].name);
  WarnUnexcitedCoordinates(result.rest_phases, nq, options.rest.q_threshold, &result.warnings);

  StaticsFit fit(initial, map);
  StageReport stage;
  stage.name = "statics";
  stage.residuals = m;
  stage.rms_before = RestForceRms(fit, result.rest_phases);
  AddRestResiduals(result.rest_phases, options, &fit);
  const ceres::Solver::Options so = MakeSolverOptions(options, ceres::DENSE_QR);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &fit.problem, &summary);
  FillSolverReport(summary, &stage);
  const double sigma2 = EvalResiduals(&fit.problem, fit.blocks).squaredNorm() / (m - np);

  DescribeStaticsParameters(&fit);
  const BlockPriors bp =
      MakeBlockPriors(options.priors, fit.names, fit.initial_values, fit.theta0);
  // The information and the sandwich's meat (each rest phase its own group, its nq
  // residuals correlated) from one Jacobian evaluation (a second after the refit with
  // priors, which also gives the posterior covariance).
  std::vector<int> phase(fit.blocks.size());
  std::iota(phase.begin(), phase.end(), 0);
  auto information_and_meat = [&] {
    return internal::CalcInformationAndMeat(&fit.problem, fit.interest, np, {}, fit.blocks,
                                            phase, static_cast<int>(phase.size()));
  };
  internal::InformationAndMeat im = information_and_meat();
  Uncertainty unc = Analyze(&fit.problem, fit.interest, fit.sizes, {}, im.information,
                            fit.names, sigma2, options.rank_tolerance, &result.warnings, bp.has);
  stage.min_relative_singular_value = unc.min_relative_singular_value;
  if (bp.any()) {
    RefitStaticsWithPriors(so, sigma2, bp, unc.identifiable, &fit, &stage);
    im = information_and_meat();
    unc.cov = PosteriorCovariance(im.information, sigma2, unc.identifiable, bp);
  }
  unc.robust_cov = RobustCovariance(im, sigma2, unc.identifiable, bp);
  stage.sandwich_groups = im.groups;
  stage.rms_after = RestForceRms(fit, result.rest_phases);
  result.model = ApplyStatics(initial, map, fit.theta_k, fit.theta_a);
  AppendStaticsEstimates(fit, bp, unc, &result);
  result.correlation.resize(0, 0);
  AppendCorrelation(unc.cov, &result);
  stage.seconds = Seconds(t0);
  result.stages.push_back(stage);
  result.seconds = stage.seconds;
  return result;
}

namespace {

// --- Damping stage (IdentifyDamping), its steps in order --------------------------------

// The fitted windows of the logs the damping stage uses.
struct TransientWindows {
  std::vector<const IdentLog*> logs;
  std::vector<std::vector<std::pair<int, int>>> windows;  // per log, [start, end) samples
  std::vector<std::vector<int>> last;  // per log, each window's last input change
};

// ln D_ii of the model (1 N s/m where it has none): the start and the reference values.
Eigen::VectorXd InitialLogDamping(const Model& model) {
  Eigen::VectorXd theta_d(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    theta_d[i] = std::log(model.damping(i, i) > 0 ? model.damping(i, i) : 1.0);
  }
  return theta_d;
}

// Windows [start, end) of one log (n >= 2 samples): one per input-change episode, a
// maximal run of samples whose input differs from the previous one (a pressure ramp is one
// episode, a step one sample), plus the log's start; each runs from the episode's first
// change to transient_window after its last change, or to the next episode. <= 0: the
// whole log.
void EpisodeWindows(const IdentLog& log, double transient_window,
                    std::vector<std::pair<int, int>>* windows, std::vector<int>* lasts) {
  const int n = log.samples();
  auto changed = [&](int k) {
    return (log.u.row(k) - log.u.row(k - 1)).cwiseAbs().maxCoeff() > 0;
  };
  std::vector<std::pair<int, int>> episodes = {{0, 0}};  // first, last change
  for (int k = 1; k < n; ++k) {
    if (!changed(k)) continue;
    if (episodes.size() > 1 && episodes.back().second == k - 1) {
      episodes.back().second = k;
    } else {
      episodes.emplace_back(k, k);
    }
  }
  for (size_t w = 0; w < episodes.size(); ++w) {
    const int begin = episodes[w].first, last = episodes[w].second;
    int end = w + 1 < episodes.size() ? episodes[w + 1].first : n;
    if (transient_window > 0) {
      while (end - 1 > last && log.t[end - 1] - log.t[last] > transient_window) --end;
    }
    if (end - begin >= 2) {
      windows->emplace_back(begin, end);
      lasts->push_back(last);
    }
  }
  if (transient_window <= 0) {
    *windows = {{0, n}};
    *lasts = {episodes.back().second};
  }
}

// The windows of every log (logs shorter than 2 samples skipped with a warning), the logs
// CHECKed against nq.
TransientWindows SelectTransientWindows(const std::vector<IdentLog>& logs, int nq,
                                        double transient_window,
                                        std::vector<std::string>* warnings) {
  TransientWindows tw;
  for (const auto& log : logs) {
    CheckIdentLog(log);
    CHECK_EQ(log.q.cols(), nq);
    if (log.samples() < 2) {
      warnings->push_back(log.name + ": shorter than 2 samples, skipped by the damping "
                                     "stage");
      continue;
    }
    std::vector<std::pair<int, int>> windows;
    std::vector<int> lasts;
    EpisodeWindows(log, transient_window, &windows, &lasts);
    tw.logs.push_back(&log);
    tw.windows.push_back(windows);
    tw.last.push_back(lasts);
  }
  return tw;
}

// Start from the equation-error estimate (linear, residuals.h) over the whole windows
// (increments much larger than the posture noise; short intervals near rest bias it low,
// errors in variables): the output-error fit then needs a few iterations. Coordinates it
// cannot estimate (not excited, or a non-positive value from noise) keep the model's
// value.
void StartAtEquationErrorDamping(const Model& model, const TransientWindows& tw,
                                 bool full_dynamics, Eigen::VectorXd* theta_d) {
  const Eigen::VectorXd d_ee = EquationErrorDamping(
      model, tw.logs, tw.windows, std::numeric_limits<int>::max() / 2, full_dynamics);
  for (int i = 0; i < model.nq(); ++i) {
    if (std::isfinite(d_ee[i]) && d_ee[i] > 0) (*theta_d)[i] = std::log(d_ee[i]);
  }
}

// Longest sample interval in the windows [s] (the RK4 substeps).
double LongestSampleInterval(const TransientWindows& tw) {
  double h = 0;
  for (size_t l = 0; l < tw.logs.size(); ++l) {
    for (const auto& [w0, w1] : tw.windows[l]) {
      for (int k = w0 + 1; k < w1; ++k) h = std::max(h, tw.logs[l]->t[k] - tw.logs[l]->t[k - 1]);
    }
  }
  return h;
}

// Steps per sample: the fewest with h_sub |lambda| <= max_step for the eigenvalue
// `rate` = |lambda| (ChooseIntegrator), h the longest sample interval; at most 1000.
constexpr double kMaxRk4Step = 0.25;
int SubstepsForRate(double rate, double h, double max_step = kMaxRk4Step) {
  return std::min(1000, std::max(1, static_cast<int>(std::ceil(rate * h / max_step - 1e-12))));
}

// The integrator rule (identify.h, IdentificationOptions::integrator). SDIRK2's step:
// z = h_sub |lambda| <= 1/4 on the modes that survive a sample. Its cost per step in rate
// evaluations, against RK4's 4: two stages of 2-3 Newton iterations (one rate evaluation
// and one LU solve each) and, with Jacobians, the sensitivities' two LU solves of 3 nq
// right-hand sides; measured on the paper's arm (identification_benchmark
// BM_FullShootingBlock: SDIRK2 / RK4 time per step with Jacobians) ~2x RK4's when this was
// set, 1.13x since the Jacobian's re-assembly and Newton's early stop (shooting_sdirk.h).
// Kept at 8: RK4, the more accurate, keeps the arms near the boundary
// (docs/identification.md).
constexpr double kMaxSdirkStep = 0.25;
constexpr double kSdirkCostPerStep = 8.0;

// |lambda| of the fastest mode, and of the fastest that survives a sample interval h
// (|Re lambda| h <= 1), over the states seen so far.
struct ModeRates {
  double fastest = 0;
  double surviving = 0;
  void Add(const Eigen::VectorXcd& lambda, double h) {
    for (int j = 0; j < lambda.size(); ++j) {
      const double a = std::abs(lambda[j]);
      fastest = std::max(fastest, a);
      if (std::abs(lambda[j].real()) * h <= 1.0) surviving = std::max(surviving, a);
    }
  }
};

struct IntegratorChoice {
  ShootingIntegrator integrator = ShootingIntegrator::kRk4;
  int substeps = 1;
};

// The rule on the rates of the full model's modes (model (2): RK4 always).
IntegratorChoice ChooseIntegratorForRates(const ModeRates& rates, double h, bool full_dynamics,
                                          IdentificationOptions::Integrator option) {
  using Option = IdentificationOptions::Integrator;
  const int n_rk4 = SubstepsForRate(rates.fastest, h);
  const int n_sd = SubstepsForRate(rates.surviving, h, kMaxSdirkStep);
  const bool sdirk = full_dynamics && (option == Option::kSdirk2 ||
                                       (option == Option::kAuto && kSdirkCostPerStep * n_sd < 4.0 * n_rk4));
  if (sdirk) return {ShootingIntegrator::kSdirk2, n_sd};
  return {ShootingIntegrator::kRk4, n_rk4};
}

// The two models compared at the start values (see CompareModels).
struct ModelComparison {
  double tau_max = 0;     // slowest time constant [s]
  double mismatch = 0;    // largest relative distance of a mode of (2) to one of (1)
  IntegratorChoice full;  // what the full model would need at the first window's start
};

// Slowest time constant [s]: D_ii / K_ii of model (2); with full_dynamics also the
// slowest decay 1 / |Re lambda| of the full model's linearisation. Whether model (2)
// holds: its modes mu = eig(-D^-1 J) against the full model's lambda =
// eig([0 I; -B^-1 J, -B^-1 D]) (J = d(f + G - A u)/dq) at the first window's start
// (qd = 0): each mu should have a lambda within kMaxQuasiStaticMismatch of it (for one
// coordinate, lambda_slow = mu (1 + 1 / (4 zeta^2) + ...)).
ModelComparison CompareModels(const Model& model, const TransientWindows& tw,
                              const Eigen::VectorXd& theta_d, bool full_dynamics, double h) {
  const int nq = model.nq();
  ModelComparison c;
  for (int i = 0; i < nq; ++i) {
    if (model.stiffness(i, i) > 0) c.tau_max = std::max(c.tau_max, std::exp(theta_d[i]) / model.stiffness(i, i));
  }
  if (tw.logs.empty() || tw.windows[0].empty()) return c;
  const int k = tw.windows[0][0].first;
  const Eigen::VectorXd q0 = tw.logs[0]->q.row(k).transpose();
  const Eigen::VectorXd u0 = tw.logs[0]->u.row(k).transpose();
  const Eigen::VectorXd d = theta_d.array().exp();
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(2 * nq), xdot;
  x0.head(nq) = q0;
  Eigen::MatrixXd fx;
  if (!CalcFullModelRate(model, x0, u0, d, &xdot, &fx)) return c;
  const Eigen::VectorXcd lambda = fx.eigenvalues();
  ModeRates rates;
  rates.Add(lambda, h);
  c.full = ChooseIntegratorForRates(rates, h, true, IdentificationOptions::Integrator::kAuto);
  const Eigen::VectorXcd mu =
      (-(d.cwiseInverse().asDiagonal() * CalcStaticForceJacobian(model, q0, u0))).eigenvalues();
  for (int i = 0; i < mu.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < lambda.size(); ++j) best = std::min(best, std::abs(lambda[j] - mu[i]));
    if (std::abs(mu[i]) > 0) c.mismatch = std::max(c.mismatch, best / std::abs(mu[i]));
  }
  if (full_dynamics) {
    // Decaying modes only: the start of a window is rarely an equilibrium of its input, and
    // there the linearisation can have modes with Re lambda >= 0 (0.7 1/s on the paper's
    // arm) that say nothing about how long the response takes to settle; counting them
    // made the full model's windows 3x longer than model (2)'s on that arm.
    double slowest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < lambda.size(); ++j) {
      if (lambda[j].real() < 0) slowest = std::min(slowest, -lambda[j].real());
    }
    if (std::isfinite(slowest)) c.tau_max = std::max(c.tau_max, 1.0 / slowest);
  }
  return c;
}

const char* IntegratorLabel(ShootingIntegrator integrator) {
  return integrator == ShootingIntegrator::kSdirk2 ? "SDIRK2" : "RK4";
}

// The warnings of the model comparison: on model (2), when inertia matters; on the full
// model (1), when model (2) would do.
std::string InertiaMattersWarning(const ModelComparison& c) {
  std::ostringstream w;
  w << "inertia matters: a mode of the quasi-static model (2) is " << 100 * c.mismatch
    << " % away from the nearest mode of the full model (1) at the start values (> "
    << 100 * kMaxQuasiStaticMismatch << " %): model (2) may misfit transients that excite "
       "that mode and bias the damping; compare with the full model (full_dynamics, "
       "--full_dynamics), which needs about "
    << c.full.substeps << " " << IntegratorLabel(c.full.integrator)
    << " substep(s) per sample here; "
       "to estimate contacts on this arm use the full-dynamics observer "
       "(softdob_estimate --observer=momentum) and calibrate its covariance on a log with "
       "motion (README, which observer when)";
  return w.str();
}

std::string QuasiStaticSufficesWarning(double mismatch, const IntegratorChoice& choice) {
  std::ostringstream w;
  w << "the quasi-static model (2)'s modes are within " << 100 * mismatch
    << " % of the full model's: model (2) fits about as well at a fraction of the cost; the "
       "full model needs "
    << choice.substeps << " " << IntegratorLabel(choice.integrator)
    << " substep(s) per sample here";
  return w.str();
}

// The shooting windows end `cut` [s] (transient_time_constants slowest time constants)
// after the window's last input change (the rest of the response says next to nothing
// about D), or at transient_window, whichever is first; cut <= 0: no such cut.
void CutWindows(double cut, TransientWindows* tw) {
  for (size_t l = 0; l < tw->logs.size() && cut > 0; ++l) {
    const IdentLog& log = *tw->logs[l];
    for (size_t w = 0; w < tw->windows[l].size(); ++w) {
      auto& [w0, w1] = tw->windows[l][w];
      const int last = tw->last[l][w];
      while (w1 - 1 > std::max(w0 + 1, last) && log.t[w1 - 1] - log.t[last] > cut) --w1;
    }
  }
}

// The integrator and its steps (IdentificationOptions::integrator, substeps): the rates of
// the rate's state Jacobian at the start values at the first and last sample of every
// window (model (2): -D^-1 d(f + G - A u)/dq; the full model: CalcFullModelRate), h the
// longest sample interval in the windows. For RK4 on a mode x' = -x / tau the relative
// error in the response is ~z^4 / 120 (3e-5 at z = 0.25), far below posture noise on any
// step worth fitting, and it is stable up to z = 2.78; the paper's arm at 100 Hz gets 1 on
// model (2).
IntegratorChoice ChooseIntegrator(const Model& model, const TransientWindows& tw,
                                  const Eigen::VectorXd& theta_d,
                                  const IdentificationOptions& options, double h) {
  const bool full_dynamics = options.full_dynamics;
  const Eigen::VectorXd d_inv = (-theta_d.array()).exp();
  ModeRates rates;
  for (size_t l = 0; l < tw.logs.size(); ++l) {
    const IdentLog& log = *tw.logs[l];
    for (const auto& [w0, w1] : tw.windows[l]) {
      for (int k : {w0, w1 - 1}) {
        Eigen::MatrixXd jac;
        if (full_dynamics) {
          Eigen::VectorXd xdot;
          if (!CalcFullModelRate(model, FullState(log, k), log.u.row(k).transpose(),
                                 theta_d.array().exp(), &xdot, &jac)) {
            continue;  // not finite at a logged state: nothing to learn about the rate
          }
        } else {
          jac = d_inv.asDiagonal() * CalcStaticForceJacobian(model, log.q.row(k).transpose(),
                                                             log.u.row(k).transpose());
        }
        rates.Add(jac.eigenvalues(), h);
      }
    }
  }
  using Option = IdentificationOptions::Integrator;
  if (options.substeps > 0) {
    const bool sdirk = full_dynamics && options.integrator == Option::kSdirk2;
    return {sdirk ? ShootingIntegrator::kSdirk2 : ShootingIntegrator::kRk4, options.substeps};
  }
  return ChooseIntegratorForRates(rates, h, full_dynamics, options.integrator);
}

// The output-error problem: one shooting chain per window, each interval a residual block
// on its start node, theta_d and (but the last) the next node.
struct ShootingProblem {
  // Node states: one block per shooting node, stable addresses (declared before the
  // problem, which refers to them).
  std::vector<std::unique_ptr<Eigen::VectorXd>> nodes;
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> blocks;
  std::vector<int> meas_rows;  // measurement rows of each block (then the continuity rows)
  std::vector<ceres::CostFunction*> block_funcs;  // owned by the problem
  std::vector<Eigen::VectorXd*> block_next;       // next node of each block, or null
  std::vector<double*> nuisance;                  // the nodes' data
  std::vector<int> block_chain;                   // the chain (window) of each block
  // The full model's start-velocity pseudo-measurements (AddStartVelocityPrior) and their
  // chains.
  std::vector<ceres::ResidualBlockId> velocity_blocks;
  std::vector<int> velocity_chain;
  // What the information and the sandwich see: the data and the pseudo-measurements.
  std::vector<ceres::ResidualBlockId> InformationBlocks() const {
    std::vector<ceres::ResidualBlockId> b = blocks;
    b.insert(b.end(), velocity_blocks.begin(), velocity_blocks.end());
    return b;
  }
  std::vector<int> InformationChains() const {
    std::vector<int> c = block_chain;
    c.insert(c.end(), velocity_chain.begin(), velocity_chain.end());
    return c;
  }
  int chains = 0;  // windows
  int n_meas = 0;  // measurement residuals
};

// The full model's first node of a window that starts at sample w0 > 0 (an input change):
// its velocity starts at the backward difference (q_w0 - q_{w0-1}) / h, which the step does
// not reach (the velocity is continuous across it; the central difference of FullState
// would include the response to the step), and the sample before the window (which this
// window does not hold; the previous window may, when it was not cut) measures it as a
// residual in the data's units [m],
//     (h qd_0 - (q_w0 - q_{w0-1})) / sqrt(2)
// (backward Euler from the node; sqrt(2): the difference of two samples' noise). On an
// overdamped arm the data say almost nothing about the velocity (its fast inertial modes
// decay within a fraction of a sample) and without this the Gauss-Newton steps move it by
// metres per second, where the implicit stages fail and Ceres rejects the step: 17 of 26
// iterations on the paper's arm (docs/identification.md). On a lightly damped arm the
// window's samples determine the velocity far better than this one difference does.
void AddStartVelocityPrior(const IdentLog& log, int w0, int nq, int node, ShootingProblem* sp) {
  CHECK_GT(w0, 0);
  Eigen::VectorXd& x0 = *sp->nodes[node];
  const double h = log.t[w0] - log.t[w0 - 1];
  x0.tail(nq) = (log.q.row(w0) - log.q.row(w0 - 1)).transpose() / h;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(nq, 2 * nq);
  a.rightCols(nq).diagonal().setConstant(h / std::sqrt(2.0));
  sp->velocity_blocks.push_back(
      sp->problem.AddResidualBlock(new ceres::NormalPrior(a, x0), nullptr, x0.data()));
  sp->velocity_chain.push_back(sp->chains - 1);
}

// The chain of window [w0, w1) of `log`: intervals of mlen samples.
void AddShootingChain(const Model& model, const IdentLog& log, int w0, int w1, int mlen,
                      const IdentificationOptions& options, const IntegratorChoice& choice,
                      double* theta_d, ShootingProblem* sp) {
  const int nq = model.nq();
  const int n = log.samples();
  const int first_node = static_cast<int>(sp->nodes.size());
  for (int k0 = w0; k0 < w1; k0 += mlen) {
    sp->nodes.push_back(std::make_unique<Eigen::VectorXd>(
        options.full_dynamics ? FullState(log, k0) : Eigen::VectorXd(log.q.row(k0).transpose())));
  }
  ++sp->chains;
  if (options.full_dynamics && w0 > 0) AddStartVelocityPrior(log, w0, nq, first_node, sp);
  int j = first_node;
  for (int k0 = w0; k0 < w1; k0 += mlen, ++j) {
    const bool has_next = k0 + mlen < w1;
    const int len = std::min(mlen, w1 - k0);
    Eigen::VectorXd tt(len + 1);
    const int avail = std::min(len + 1, n - k0);
    tt.head(avail) = log.t.segment(k0, avail);
    if (avail < len + 1) tt[len] = tt[len - 1];  // unused: no step after the last sample
    ceres::CostFunction* f =
        options.full_dynamics
            ? FullShootingResidual::Create(model, tt, log.q.middleRows(k0, len),
                                           log.u.middleRows(k0, len), choice.substeps, has_next,
                                           options.continuity_weight,
                                           options.sensitivity_refresh, choice.integrator)
            : ShootingResidual::Create(model, tt, log.q.middleRows(k0, len),
                                       log.u.middleRows(k0, len), choice.substeps, has_next,
                                       options.continuity_weight, options.sensitivity_refresh);
    std::vector<double*> params = {sp->nodes[j]->data(), theta_d};
    if (has_next) params.push_back(sp->nodes[j + 1]->data());
    sp->blocks.push_back(sp->problem.AddResidualBlock(f, nullptr, params));
    sp->block_funcs.push_back(f);
    sp->block_next.push_back(has_next ? sp->nodes[j + 1].get() : nullptr);
    sp->block_chain.push_back(sp->chains - 1);
    sp->meas_rows.push_back(len * nq);
    sp->n_meas += len * nq;
  }
}

// Every window's chain; shooting_interval 0: one interval per window (single shooting of
// each window).
void AddShootingChains(const Model& model, const TransientWindows& tw,
                       const IdentificationOptions& options, const IntegratorChoice& choice,
                       double* theta_d, ShootingProblem* sp) {
  const int mlen = options.shooting_interval > 0 ? options.shooting_interval
                                                 : std::numeric_limits<int>::max() / 2;
  for (size_t l = 0; l < tw.logs.size(); ++l) {
    for (const auto& [w0, w1] : tw.windows[l]) {
      AddShootingChain(model, *tw.logs[l], w0, w1, mlen, options, choice, theta_d, sp);
    }
  }
  for (auto& n : sp->nodes) sp->nuisance.push_back(n->data());
}

// RMS of the measurement residuals (output error [m]) at the current parameters; *all
// (may be null): every residual of the data blocks (measurement and continuity).
double OutputRms(ShootingProblem* sp, Eigen::VectorXd* all = nullptr) {
  const Eigen::VectorXd r = EvalResiduals(&sp->problem, sp->blocks);
  if (all != nullptr) *all = r;
  double ss = 0;
  int row = 0;
  for (size_t b = 0; b < sp->blocks.size(); ++b) {
    ss += r.segment(row, sp->meas_rows[b]).squaredNorm();
    row += sp->problem.GetCostFunctionForResidualBlock(sp->blocks[b])->num_residuals();
  }
  return std::sqrt(ss / sp->n_meas);
}

// Nodes after the first of each chain start on the simulated trajectory from it (zero
// continuity residuals), not on the noisy samples: with the continuity weight the
// noisy start would dominate the cost and make Gauss-Newton crawl along the constraint.
void StartNodesOnTrajectory(double continuity_weight, ShootingProblem* sp) {
  for (size_t b = 0; b < sp->blocks.size(); ++b) {
    if (sp->block_next[b] == nullptr) continue;
    const ceres::CostFunction* f = sp->block_funcs[b];
    std::vector<double*> params;
    sp->problem.GetParameterBlocksForResidualBlock(sp->blocks[b], &params);
    Eigen::VectorXd r(f->num_residuals());
    // A chain that diverges from its start keeps its nodes on the samples.
    if (!f->Evaluate(params.data(), r.data(), nullptr)) continue;
    *sp->block_next[b] += r.tail(sp->block_next[b]->size()) / continuity_weight;
  }
}

// A damping the logs do not determine drifts along its flat direction (to 1e164 N s/m
// seen on the twin's elongations), which would break every model that uses it: it keeps
// the initial model's value (said in a warning, AppendDampingEstimates), or starts the fit
// with priors at its prior's value. With priors, the second solve (identify.h); those
// without a prior stay at the initial value (the caller then computes the posterior
// covariance). True when the parameters moved (a reset or the second solve).
bool ResolveUndeterminedDamping(const ceres::Solver::Options& so, double sigma2,
                                const BlockPriors& bp, const Eigen::VectorXd& theta_d0,
                                const std::vector<bool>& identifiable, ShootingProblem* sp,
                                Eigen::VectorXd* theta_d, StageReport* stage) {
  const int nq = static_cast<int>(theta_d->size());
  bool moved = false;
  for (int i = 0; i < nq; ++i) {
    if (identifiable[i]) continue;
    (*theta_d)[i] = bp.has[i] ? bp.theta_mean[i] : theta_d0[i];
    moved = true;
  }
  if (!bp.any()) return moved;
  AddPriorBlock(&sp->problem, theta_d->data(), 0, nq, bp, std::sqrt(std::max(sigma2, kVarianceFloor)));
  SolveWithPriors(so, &sp->problem, stage);
  for (int i = 0; i < nq; ++i) {  // those without a prior stay at the initial value
    if (!identifiable[i] && !bp.has[i]) (*theta_d)[i] = theta_d0[i];
  }
  stage->rms_after = OutputRms(sp);
  return true;
}

// The damping estimates (a warning for each kept at its initial value), standard errors by
// the delta method.
void AppendDampingEstimates(const std::vector<std::string>& names,
                            const Eigen::VectorXd& theta_d0, const Eigen::VectorXd& theta_d,
                            const BlockPriors& bp, const Uncertainty& unc,
                            IdentificationResult* result) {
  const int nq = static_cast<int>(theta_d.size());
  for (int i = 0; i < nq; ++i) {
    if (!unc.identifiable[i] && !bp.has[i]) {
      result->warnings.push_back(names[i] + " kept at its initial value " +
                                 std::to_string(std::exp(theta_d0[i])) +
                                 " N s/m (not identifiable from these logs)");
    }
  }
  for (int i = 0; i < nq; ++i) {
    ParameterEstimate e;
    e.name = names[i];
    e.unit = "N s/m";
    e.initial = std::exp(theta_d0[i]);
    e.value = std::exp(theta_d[i]);
    e.identifiable = unc.identifiable[i];
    if (bp.has[i]) {
      e.prior_value = bp.prior[i].value;
      e.prior_sd = bp.prior[i].sd;
    }
    e.std_error = e.identifiable || bp.has[i] ? e.value * std::sqrt(unc.cov(i, i)) : kNaN;
    e.std_error_sandwich = e.value * std::sqrt(unc.robust_cov(i, i));
    result->parameters.push_back(e);
  }
}

}  // namespace

void IdentifyDamping(const std::vector<IdentLog>& logs, const IdentificationOptions& options,
                     IdentificationResult* result) {
  const std::string invalid = options.Validate();
  CHECK(invalid.empty()) << invalid;
  const auto t0 = std::chrono::steady_clock::now();
  const Model& model = result->model;
  const int nq = model.nq();
  Eigen::VectorXd theta_d = InitialLogDamping(model);
  const Eigen::VectorXd theta_d0 = theta_d;

  // Windows, start values, the model check, the windows' cut and the RK4 substeps.
  TransientWindows tw =
      SelectTransientWindows(logs, nq, options.transient_window, &result->warnings);
  StartAtEquationErrorDamping(model, tw, options.full_dynamics, &theta_d);
  const double h = LongestSampleInterval(tw);
  const ModelComparison models = CompareModels(model, tw, theta_d, options.full_dynamics, h);
  if (!options.full_dynamics && models.mismatch > kMaxQuasiStaticMismatch) {
    result->warnings.push_back(InertiaMattersWarning(models));
  }
  CutWindows(options.transient_time_constants * models.tau_max, &tw);
  const IntegratorChoice choice = ChooseIntegrator(model, tw, theta_d, options, h);
  if (options.full_dynamics && models.mismatch <= kMaxQuasiStaticMismatch) {
    result->warnings.push_back(QuasiStaticSufficesWarning(models.mismatch, choice));
  }

  // The output-error fit.
  ShootingProblem sp;
  AddShootingChains(model, tw, options, choice, theta_d.data(), &sp);
  StageReport stage;
  stage.name = "damping";
  stage.residuals = sp.n_meas;
  stage.integrator = ShootingIntegratorName(choice.integrator);
  stage.substeps = choice.substeps;
  stage.rk4_substeps = choice.integrator == ShootingIntegrator::kRk4 ? choice.substeps : 0;
  if (sp.chains == 0) {
    result->warnings.push_back("damping not identified: no usable log");
    return;
  }
  {  // RMS at the initial model's damping (the fit starts from the equation-error one);
     // NaN when its simulated transients diverge
    const Eigen::VectorXd start = theta_d;
    theta_d = theta_d0;
    try {
      stage.rms_before = OutputRms(&sp);
    } catch (const InputError&) {
      stage.rms_before = kNaN;
    }
    theta_d = start;
  }
  StartNodesOnTrajectory(options.continuity_weight, &sp);
  const ceres::Solver::Options so = MakeSolverOptions(options, ceres::SPARSE_NORMAL_CHOLESKY);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &sp.problem, &summary);
  FillSolverReport(summary, &stage);
  Eigen::VectorXd residuals;
  stage.rms_after = OutputRms(&sp, &residuals);

  // Uncertainty, undetermined dampings and priors, the estimates.
  // Free parameters: the damping plus one initial state per chain (continuity pins the rest).
  const int free = nq + (options.full_dynamics ? 2 * nq : nq) * sp.chains;
  const double sigma2 = residuals.squaredNorm() / std::max(1, sp.n_meas - free);
  const ParameterMap map = MakeParameterMap(model, StiffnessParametrisation::kPerCoordinate,
                                            ActuationParametrisation::kFixed, nullptr);
  std::vector<double> initial_values(nq);
  for (int i = 0; i < nq; ++i) initial_values[i] = std::exp(theta_d0[i]);
  const BlockPriors bp = MakeBlockPriors(options.priors, map.d_names, initial_values, theta_d0);
  // The information and the sandwich's meat (each window, a shooting chain, its own group)
  // from one Jacobian evaluation (a second when the parameters move after the analysis,
  // which with priors also gives the posterior covariance).
  auto information_and_meat = [&] {
    return internal::CalcInformationAndMeat(&sp.problem, {theta_d.data()}, nq, sp.nuisance,
                                            sp.InformationBlocks(), sp.InformationChains(),
                                            sp.chains);
  };
  internal::InformationAndMeat im = information_and_meat();
  Uncertainty unc = Analyze(&sp.problem, {theta_d.data()}, {nq}, sp.nuisance, im.information,
                            map.d_names, sigma2, options.rank_tolerance, &result->warnings,
                            bp.has);
  stage.min_relative_singular_value = unc.min_relative_singular_value;
  if (ResolveUndeterminedDamping(so, sigma2, bp, theta_d0, unc.identifiable, &sp, &theta_d,
                                 &stage)) {
    im = information_and_meat();
  }
  if (bp.any()) unc.cov = PosteriorCovariance(im.information, sigma2, unc.identifiable, bp);
  unc.robust_cov = RobustCovariance(im, sigma2, unc.identifiable, bp);
  stage.sandwich_groups = im.groups;
  AppendDampingEstimates(map.d_names, theta_d0, theta_d, bp, unc, result);
  AppendCorrelation(unc.cov, result);
  result->model = ApplyDamping(model, theta_d);
  stage.seconds = Seconds(t0);
  result->stages.push_back(stage);
  result->seconds += stage.seconds;
}

IdentificationResult Identify(const Model& initial, const std::vector<IdentLog>& logs,
                              const IdentificationOptions& options) {
  IdentificationResult result = IdentifyStatics(initial, logs, options);
  if (options.transients) IdentifyDamping(logs, options, &result);
  if (options.check_consistency) CheckConsistency(initial, logs, options, &result);
  return result;
}

namespace {

// A parameter's consistency check (identify.h 4), null when it was not checked.
nlohmann::json ConsistencyJson(const ParameterEstimate& p) {
  if (!std::isfinite(p.consistency_statistic)) return nullptr;
  return {{"group_values", p.group_values},
          {"group_std_errors", p.group_std_errors},
          {"statistic", p.consistency_statistic},
          {"threshold", p.consistency_threshold},
          {"inconsistent", p.inconsistent}};
}

}  // namespace

std::string FormatSummaryJson(const IdentificationResult& result,
                              const IdentificationOptions& options) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j;
  j["options"] = {{"stiffness", StiffnessParametrisationName(options.stiffness)},
                  {"actuation", ActuationParametrisationName(options.actuation)},
                  {"loss", options.loss},
                  {"loss_scale_N", options.loss_scale},
                  {"rest_threshold_m", options.rest.q_threshold},
                  {"rest_dwell_s", options.rest.dwell},
                  {"transients", options.transients},
                  {"shooting_interval_samples", options.shooting_interval},
                  {"substeps", options.substeps},
                  {"prior_default_sd", options.priors.default_sd},
                  {"priors_given", static_cast<int>(options.priors.by_name.size())}};
  j["parameters"] = json::array();
  for (const auto& p : result.parameters) {
    j["parameters"].push_back({{"name", p.name},
                               {"unit", p.unit},
                               {"initial", p.initial},
                               {"value", p.value},
                               {"std_error", num(p.std_error)},
                               {"std_error_sandwich", num(p.std_error_sandwich)},
                               {"identifiable", p.identifiable},
                               {"prior", p.prior_sd > 0 ? json{{"value", p.prior_value},
                                                               {"sd", p.prior_sd}}
                                                        : json(nullptr)},
                               {"consistency", ConsistencyJson(p)}});
  }
  json corr = json::array();
  for (int a = 0; a < result.correlation.rows(); ++a) {
    json row = json::array();
    for (int b = 0; b < result.correlation.cols(); ++b) row.push_back(num(result.correlation(a, b)));
    corr.push_back(row);
  }
  j["correlation"] = corr;
  j["stages"] = json::array();
  for (const auto& s : result.stages) {
    j["stages"].push_back({{"name", s.name},
                           {"residuals", s.residuals},
                           {"rms_before", num(s.rms_before)},
                           {"rms_after", s.rms_after},
                           {"rms_unit", s.name == "statics" ? "N" : "m"},
                           {"iterations", s.iterations},
                           {"rejected_steps", s.rejected_steps},
                           {"seconds", s.seconds},
                           {"converged", s.converged},
                           {"termination", s.termination},
                           {"min_relative_singular_value", s.min_relative_singular_value},
                           {"rk4_substeps", s.rk4_substeps},
                           {"integrator", s.integrator.empty() ? json(nullptr) : json(s.integrator)},
                           {"substeps", s.substeps},
                           {"sandwich_groups", s.sandwich_groups}});
  }
  j["rest_phases"] = json::array();
  for (const auto& p : result.rest_phases) {
    j["rest_phases"].push_back({{"log", p.log}, {"begin", p.begin}, {"end", p.end}});
  }
  j["seconds"] = result.seconds;
  j["consistency_groups"] = result.consistency_groups.empty() ? json(nullptr)
                                                              : json(result.consistency_groups);
  j["warnings"] = result.warnings;
  return j.dump(2) + "\n";
}

}  // namespace softdob
