#include "estimation/estimate_covariance.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "estimation/contact_detector.h"  // ChiSquareQuantile
#include "problems/errors.h"

namespace softdob {
namespace {

bool CheckSymmetricPsd(const Eigen::MatrixXd& m, int n, const std::string& name,
                       std::string* error) {
  if (m.rows() != n || m.cols() != n) {
    *error = name + ": expected " + std::to_string(n) + "x" + std::to_string(n) + ", got " +
             std::to_string(m.rows()) + "x" + std::to_string(m.cols());
    return false;
  }
  if (!m.allFinite()) {
    *error = name + ": non-finite entries";
    return false;
  }
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    *error = name + ": not symmetric";
    return false;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m, Eigen::EigenvaluesOnly);
  if (n > 0 && es.eigenvalues().minCoeff() < -1e-12 * scale) {
    *error = name + ": not positive semi-definite (eigenvalue " +
             std::to_string(es.eigenvalues().minCoeff()) + ")";
    return false;
  }
  return true;
}

// Fraction of the variance of an exponentially correlated signal (correlation time tau)
// that is left after removing its mean over a window of length T.
double WindowVarianceFraction(double T, double tau) {
  const double r = tau / T;
  return 1.0 - 2.0 * r * (1.0 - r * (1.0 - std::exp(-T / tau)));
}

}  // namespace

bool TauCovarianceModel::IsValid(std::string* error) const {
  const int n = nq();
  if (n < 1) {
    *error = "model_error: empty";
    return false;
  }
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    *error = "gamma: must be positive, got " + std::to_string(gamma);
    return false;
  }
  if (!(gp_variance_scale >= 0.0 && gp_variance_scale <= 1.0)) {
    *error = "gp_variance_scale: must be in [0, 1], got " + std::to_string(gp_variance_scale);
    return false;
  }
  if (!CheckSymmetricPsd(noise_intensity, n, "noise_intensity", error)) return false;
  if (!CheckSymmetricPsd(model_error, n, "model_error", error)) return false;
  if (has_motion_term()) {
    if (motion_gain.rows() != n || motion_gain.cols() != 2) {
      *error = "motion_gain: expected " + std::to_string(n) + "x2";
      return false;
    }
    if (!motion_gain.allFinite() || motion_gain.minCoeff() < 0.0) {
      *error = "motion_gain: entries must be finite and >= 0";
      return false;
    }
    if (!motion_floor.allFinite() || motion_floor.minCoeff() < 0.0) {
      *error = "motion_floor: entries must be finite and >= 0";
      return false;
    }
    if (!motion_filter.IsValid(error)) {
      *error = "motion_filter: " + *error;
      return false;
    }
  }
  const Eigen::MatrixXd total = 0.5 * gamma * noise_intensity + model_error;
  Eigen::LLT<Eigen::MatrixXd> llt(total);
  if (llt.info() != Eigen::Success) {
    *error = "gamma W / 2 + model_error: not positive definite";
    return false;
  }
  return true;
}

void CalcTauCovariance(const TauCovarianceModel& model, double gamma,
                       const Eigen::VectorXd& gp_var, const Eigen::Vector2d& motion,
                       Eigen::MatrixXd* cov) {
  CalcTauCovariance(model, gamma, gp_var, cov);
  if (model.has_motion_term()) {
    cov->diagonal() += model.motion_gain * (motion - model.motion_floor).cwiseMax(0.0);
  }
}

MotionFeatures::MotionFeatures(int nq, const FilteredDerivativeOptions& filter)
    : filter_(nq, filter) {}

const Eigen::Vector2d& MotionFeatures::Update(double t, const Eigen::VectorXd& q, double gamma) {
  if (!started_) {
    filter_.Reset(t, q);
    started_ = true;
    t_ = t;
    h_.setZero();
    return h_;
  }
  CHECK_GT(t, t_) << "MotionFeatures: time must increase";
  const double dt = t - t_;
  t_ = t;
  filter_.Update(t, q);
  const FilteredDerivativeOptions& o = filter_.options();
  const double w2 = o.bandwidth * o.bandwidth, zw2 = 2.0 * o.zeta * o.bandwidth;
  const Eigen::VectorXd& v = filter_.qd();
  const Eigen::VectorXd& y = filter_.y();
  double v2 = 0.0, a2 = 0.0;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double a = w2 * (q[i] - y[i]) - zw2 * v[i];  // y'' of the filter: qdd_f
    v2 += v[i] * v[i];
    a2 += a * a;
  }
  const double alpha = 1.0 - std::exp(-gamma * dt);  // LP_gamma, input held over the step
  h_[0] += alpha * (v2 - h_[0]);
  h_[1] += alpha * (a2 - h_[1]);
  return h_;
}

void CalcTauCovariance(const TauCovarianceModel& model, double gamma,
                       const Eigen::VectorXd& gp_var, Eigen::MatrixXd* cov) {
  const int n = model.nq();
  CHECK(gp_var.size() == 0 || gp_var.size() == n)
      << "gp_var: expected " << n << " or 0, got " << gp_var.size();
  // Sigma = gamma W / 2 + Sigma_model + diag(var_GP)
  *cov = 0.5 * gamma * model.noise_intensity + model.model_error;
  if (model.use_gp_variance && gp_var.size() == n) {
    cov->diagonal() += model.gp_variance_scale * gp_var;
  }
}

TauCovariancePredictor::TauCovariancePredictor(const TauCovarianceModel& model,
                                               std::shared_ptr<GpCorrection> gp)
    : model_(model), gp_(std::move(gp)), gp_mean_(model.nq()), gp_var_(model.nq()) {
  std::string error;
  CHECK(model_.IsValid(&error)) << "covariance model: " << error;
  if (gp_) CHECK_EQ(gp_->nq(), model_.nq()) << "GP output size";
  gp_var_.setZero();
}

void TauCovariancePredictor::Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                  double gamma, Eigen::MatrixXd* cov) {
  if (gp_ && model_.use_gp_variance) {
    gp_->CalcWithVariance(q, u, &gp_mean_, &gp_var_);
  } else {
    gp_var_.setZero();
  }
  CalcTauCovariance(model_, gamma, gp_var_, cov);
}

void TauCovariancePredictor::Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                  double gamma, const Eigen::Vector2d& motion,
                                  Eigen::MatrixXd* cov) {
  Calc(q, u, gamma, cov);
  if (model_.has_motion_term()) {
    cov->diagonal() += model_.motion_gain * (motion - model_.motion_floor).cwiseMax(0.0);
  }
}

bool CovarianceCalibrationOptions::IsValid(std::string* error) const {
  if (!std::isfinite(settle_time) || !std::isfinite(hold_settle_time) ||
      !std::isfinite(min_window)) {
    *error = "settle_time, hold_settle_time, min_window: must be finite";
    return false;
  }
  if (!std::isfinite(min_motion_time)) {
    *error = "min_motion_time: must be finite";
    return false;
  }
  if (!(u_tolerance >= 0.0) || !std::isfinite(u_tolerance)) {
    *error = "u_tolerance: must be >= 0, got " + std::to_string(u_tolerance);
    return false;
  }
  return true;
}

namespace {

// The calibration's time scales [s]: the observer's correlation time 1 / gamma and the
// options' settle times and shortest hold window (defaults from it where <= 0).
struct CalibrationTimes {
  double tau_c = 0, settle = 0, hold_settle = 0, min_window = 0;
};

// Throws InputError on invalid options or gamma, or sizes that disagree; the times.
CalibrationTimes CheckCalibrationInputs(const Eigen::VectorXd& t, const Eigen::MatrixXd& u,
                                        const Eigen::MatrixXd& tau_hat,
                                        const Eigen::MatrixXd& gp_var, double gamma,
                                        const CovarianceCalibrationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("", 0, "covariance calibration", error);
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    throw InputError("", 0, "gamma", "must be positive, got " + std::to_string(gamma));
  }
  const Eigen::Index N = t.size();
  const int nq = static_cast<int>(tau_hat.cols());
  auto size_error = [&](const std::string& what, Eigen::Index got) {
    return InputError("", 0, what,
                      "expected " + std::to_string(N) + " rows, got " + std::to_string(got));
  };
  if (tau_hat.rows() != N) throw size_error("tau_hat", tau_hat.rows());
  if (u.rows() != N) throw size_error("u", u.rows());
  const bool has_gp = gp_var.cols() > 0;
  if (has_gp && (gp_var.rows() != N || gp_var.cols() != nq)) {
    throw InputError("", 0, "gp_var", "expected " + std::to_string(N) + "x" +
                                          std::to_string(nq) + ", got " +
                                          std::to_string(gp_var.rows()) + "x" +
                                          std::to_string(gp_var.cols()));
  }
  if (N < 2 || nq < 1) throw InputError("", 0, "calibration log", "fewer than 2 samples");
  CalibrationTimes c;
  c.tau_c = 1.0 / gamma;
  c.settle = options.settle_time > 0 ? options.settle_time : 5.0 * c.tau_c;
  c.hold_settle = options.hold_settle_time > 0 ? options.hold_settle_time : 5.0 * c.tau_c;
  c.min_window = options.min_window > 0 ? options.min_window : 4.0 * c.tau_c;
  return c;
}

// M = mean tau tau^T after the settle time; the mean GP covariance over the same samples
// (has_gp). Throws InputError when no sample is left.
void CalcSecondMoment(const Eigen::VectorXd& t, const Eigen::MatrixXd& tau_hat,
                      const Eigen::MatrixXd& gp_var, bool has_gp, double settle,
                      CovarianceCalibration* out) {
  const int nq = static_cast<int>(tau_hat.cols());
  out->second_moment = Eigen::MatrixXd::Zero(nq, nq);
  out->mean_gp_cov = Eigen::MatrixXd::Zero(nq, nq);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (t[k] - t[0] < settle) continue;
    const Eigen::VectorXd e = tau_hat.row(k).transpose();
    out->second_moment += e * e.transpose();
    if (has_gp) out->mean_gp_cov.diagonal() += gp_var.row(k).transpose();
    ++out->samples;
  }
  if (out->samples == 0) {
    throw InputError("", 0, "calibration log",
                     "no samples after the settle time of " + std::to_string(settle) + " s");
  }
  out->second_moment /= out->samples;
  out->mean_gp_cov /= out->samples;
}

// Noise: covariance about the mean within each hold window (u within u_tolerance of its
// start), corrected for the mean's share of an exponentially correlated signal, weighted by
// window length. Throws InputError when no window is long enough.
void CalcNoiseCovariance(const Eigen::VectorXd& t, const Eigen::MatrixXd& u,
                         const Eigen::MatrixXd& tau_hat, const CalibrationTimes& times,
                         double u_tolerance, CovarianceCalibration* out,
                         std::vector<bool>* in_hold) {
  const Eigen::Index N = t.size();
  in_hold->assign(N, false);
  const int nq = static_cast<int>(tau_hat.cols());
  Eigen::MatrixXd noise = Eigen::MatrixXd::Zero(nq, nq);
  Eigen::Index hold_start = 0;
  auto close_window = [&](Eigen::Index end) {  // samples [hold_start, end)
    // A hold the log meant to have at this gain: at least the settle time long (shorter
    // runs of u are motion: a ramp's samples, the steps of a motion segment).
    const double length = t[end - 1] - t[hold_start];
    if (length >= times.hold_settle) ++out->holds;
    out->longest_hold = std::max(out->longest_hold, length);
    Eigen::Index k0 = hold_start;
    while (k0 < end && t[k0] - t[hold_start] < times.hold_settle) ++k0;
    while (k0 < end && t[k0] - t[0] < times.settle) ++k0;
    const double T = k0 < end ? t[end - 1] - t[k0] : 0.0;
    if (end - k0 < 3 || T < times.min_window) {
      if (length >= times.hold_settle) out->short_hold_time += T;  // settled, but too short
      return;
    }
    const Eigen::MatrixXd block = tau_hat.middleRows(k0, end - k0);
    const Eigen::RowVectorXd mean = block.colwise().mean();
    const Eigen::MatrixXd d = block.rowwise() - mean;
    const Eigen::MatrixXd cov = d.transpose() * d / static_cast<double>(end - k0);
    noise += T * cov / WindowVarianceFraction(T, times.tau_c);
    for (Eigen::Index k = k0; k < end; ++k) (*in_hold)[k] = true;
    out->window_time += T;
    ++out->windows;
  };
  for (Eigen::Index k = 1; k < N; ++k) {
    if ((u.row(k) - u.row(hold_start)).cwiseAbs().maxCoeff() > u_tolerance) {
      close_window(k);
      hold_start = k;
    }
  }
  close_window(N);
  out->model.gamma = 1.0 / times.tau_c;
  out->hold_settle_time = times.hold_settle;
  out->min_window = times.min_window;
  out->u_tolerance = u_tolerance;
  if (out->windows == 0) {
    throw InputError("", 0, "calibration log", "no hold window: " + HoldRequirementText(*out));
  }
  out->noise_cov = noise / out->window_time;
  out->noise_cov = 0.5 * (out->noise_cov + out->noise_cov.transpose());
}

// Sigma_model(kappa) = PSD part of M - Sigma_noise - kappa mean GP covariance, and the
// trace clipped off. Diagonal: the model error is a bias per posture, and a calibration
// run has few postures (a full nq x nq estimate from fewer than nq holds is rank deficient
// and far too confident in the directions those holds did not excite).
Eigen::MatrixXd ModelErrorFor(const CovarianceCalibration& c, double kappa, double* clipped) {
  const int nq = static_cast<int>(c.second_moment.rows());
  const Eigen::VectorXd rest = (c.second_moment - c.noise_cov - kappa * c.mean_gp_cov).diagonal();
  *clipped = 0.0;
  Eigen::MatrixXd me = Eigen::MatrixXd::Zero(nq, nq);
  for (int i = 0; i < nq; ++i) {
    if (rest[i] < 0) *clipped += -rest[i];
    me(i, i) = std::max(rest[i], 0.0);
  }
  return me;
}

// Sigma_model's diagonal at kappa and, with motion features, the motion gains (header):
// Sigma_model from the settled hold samples alone (at rest), then per coordinate the
// non-negative least-squares fit of y_i = tau_i^2 - Sigma_noise,ii - kappa var_GP,i -
// Sigma_model,ii on the features above their rest floor, over the samples after the settle
// time outside the holds. Without features, ModelErrorFor (the second moment over every
// sample after the settle time, as before the motion term).
struct ErrorFit {
  Eigen::MatrixXd model_error, motion_gain;
  Eigen::Vector2d motion_floor = Eigen::Vector2d::Zero();
  double clipped = 0.0;
};

// argmin_{b >= 0} ||X b - y||^2 from X^T X (n x n, n <= 3), X^T y, y^T y: the best
// feasible solution over the 2^n sets of free variables.
Eigen::VectorXd NonNegativeLeastSquares(const Eigen::MatrixXd& XtX, const Eigen::VectorXd& Xty,
                                        double yty) {
  const int n = static_cast<int>(Xty.size());
  CHECK(n >= 1 && n <= 3);
  Eigen::VectorXd best = Eigen::VectorXd::Zero(n);
  double best_sse = yty;
  for (int mask = 1; mask < (1 << n); ++mask) {
    int idx[3], m = 0;
    for (int j = 0; j < n; ++j) {
      if (mask & (1 << j)) idx[m++] = j;
    }
    Eigen::MatrixXd A(m, m);
    Eigen::VectorXd r(m);
    for (int a = 0; a < m; ++a) {
      r[a] = Xty[idx[a]];
      for (int c = 0; c < m; ++c) A(a, c) = XtX(idx[a], idx[c]);
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::VectorXd x = ldlt.solve(r);
    if (!x.allFinite() || x.minCoeff() < 0.0) continue;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    for (int a = 0; a < m; ++a) b[idx[a]] = x[a];
    const double sse = yty - 2.0 * b.dot(Xty) + b.dot(XtX * b);
    if (sse < best_sse) {
      best_sse = sse;
      best = b;
    }
  }
  return best;
}

// The median of each feature over the settled hold samples: the velocity filter's noise
// floor at rest (q noise alone gives a filtered speed and acceleration).
Eigen::Vector2d RestFloor(const Eigen::MatrixXd& motion, const std::vector<bool>& in_hold) {
  Eigen::Vector2d floor = Eigen::Vector2d::Zero();
  for (int j = 0; j < 2; ++j) {
    std::vector<double> v;
    for (Eigen::Index k = 0; k < motion.rows(); ++k) {
      if (in_hold[k]) v.push_back(motion(k, j));
    }
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    floor[j] = v[v.size() / 2];
  }
  return floor;
}

// Sigma_model at rest: diag(mean over the settled holds of tau^2 - noise - kappa var_GP),
// clipped at 0 (the clipped trace into *clipped).
Eigen::MatrixXd RestModelError(const Eigen::MatrixXd& tau_hat, const Eigen::MatrixXd& gp_var,
                               const std::vector<bool>& in_hold, double kappa,
                               const CovarianceCalibration& c, double* clipped) {
  const int nq = static_cast<int>(tau_hat.cols());
  const bool has_gp = gp_var.cols() > 0;
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(nq);
  int64_t n = 0;
  for (Eigen::Index k = 0; k < tau_hat.rows(); ++k) {
    if (!in_hold[k]) continue;
    for (int i = 0; i < nq; ++i) {
      sum[i] += tau_hat(k, i) * tau_hat(k, i) - (has_gp ? kappa * gp_var(k, i) : 0.0);
    }
    ++n;
  }
  CHECK_GT(n, 0) << "no settled hold sample (CalcNoiseCovariance throws first)";
  Eigen::MatrixXd me = Eigen::MatrixXd::Zero(nq, nq);
  *clipped = 0.0;
  for (int i = 0; i < nq; ++i) {
    const double rest = sum[i] / n - c.noise_cov(i, i);
    if (rest < 0) *clipped += -rest;
    me(i, i) = std::max(rest, 0.0);
  }
  return me;
}

ErrorFit FitModelError(const Eigen::VectorXd& t, const Eigen::MatrixXd& tau_hat,
                       const Eigen::MatrixXd& gp_var, const Eigen::MatrixXd& motion,
                       const std::vector<bool>& in_hold, double settle, double kappa,
                       const CovarianceCalibration& c) {
  ErrorFit f;
  if (motion.cols() == 0) {
    f.model_error = ModelErrorFor(c, kappa, &f.clipped);
    return f;
  }
  const int nq = static_cast<int>(tau_hat.cols());
  const bool has_gp = gp_var.cols() > 0;
  f.model_error = RestModelError(tau_hat, gp_var, in_hold, kappa, c, &f.clipped);
  f.motion_floor = RestFloor(motion, in_hold);
  // Regressors max(0, h - floor) / s, s their RMS over the motion samples (conditioning).
  auto excess = [&](Eigen::Index k) {
    return (motion.row(k).transpose() - f.motion_floor).cwiseMax(0.0).eval();
  };
  Eigen::Vector2d rms = Eigen::Vector2d::Zero();
  int64_t n = 0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (t[k] - t[0] < settle || in_hold[k]) continue;
    rms += excess(k).cwiseAbs2();
    ++n;
  }
  rms = (rms / std::max<int64_t>(n, 1)).cwiseSqrt();
  for (int j = 0; j < 2; ++j) rms[j] = rms[j] > 0.0 ? rms[j] : 1.0;
  Eigen::MatrixXd XtX = Eigen::MatrixXd::Zero(2, 2), Xty = Eigen::MatrixXd::Zero(2, nq);
  Eigen::VectorXd yty = Eigen::VectorXd::Zero(nq);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (t[k] - t[0] < settle || in_hold[k]) continue;
    const Eigen::Vector2d x = excess(k).cwiseQuotient(rms);
    XtX += x * x.transpose();
    for (int i = 0; i < nq; ++i) {
      const double y = tau_hat(k, i) * tau_hat(k, i) - c.noise_cov(i, i) -
                       (has_gp ? kappa * gp_var(k, i) : 0.0) - f.model_error(i, i);
      Xty.col(i) += y * x;
      yty[i] += y * y;
    }
  }
  f.motion_gain = Eigen::MatrixXd::Zero(nq, 2);
  for (int i = 0; i < nq; ++i) {
    const Eigen::VectorXd b = NonNegativeLeastSquares(XtX, Xty.col(i), yty[i]);
    f.motion_gain(i, 0) = b[0] / rms[0];
    f.motion_gain(i, 1) = b[1] / rms[1];
  }
  return f;
}

// The motion the log holds: seconds after the settle time outside the settled hold
// windows. Throws InputError below the minimum.
void CheckMotion(const Eigen::VectorXd& t, const std::vector<bool>& in_hold,
                 const CalibrationTimes& times, const CovarianceCalibrationOptions& o,
                 CovarianceCalibration* out) {
  double moving = 0.0;
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    if (t[k] - t[0] >= times.settle && !in_hold[k]) moving += t[k] - t[k - 1];
  }
  out->motion_time = moving;
  out->required_motion_time = o.min_motion_time > 0 ? o.min_motion_time : 20.0 * times.tau_c;
  if (moving < out->required_motion_time) {
    throw InputError("", 0, "calibration log",
                     "the motion term needs " + std::to_string(out->required_motion_time) +
                         " s of contact-free motion (steps and ramps of u, outside holds of at "
                         "least " + std::to_string(times.hold_settle + times.min_window) +
                         " s); the log has " + std::to_string(moving) +
                         " s. Record more motion, or calibrate without the motion term");
  }
}

// kappa: on a grid in [0, 1], the value of largest Gaussian likelihood of the samples
// after the settle time under Sigma_k(kappa) = Sigma_noise + kappa diag(var_GP,k) +
// Sigma_model(kappa), or (match_tail) of the closest chi-square tail rates (header); sets
// out->tail_mismatch. Needs the GP variance (mean_gp_cov with a positive trace).
double ChooseGpVarianceScale(const Eigen::VectorXd& t, const Eigen::MatrixXd& tau_hat,
                             const Eigen::MatrixXd& gp_var, const Eigen::MatrixXd& motion,
                             const std::vector<bool>& in_hold, double settle, bool match_tail,
                             CovarianceCalibration* out) {
  const Eigen::Index N = t.size();
  const int nq = static_cast<int>(tau_hat.cols());
  // Tail levels p and their chi-square(nq) quantiles Q(1 - p).
  constexpr double kLevels[3] = {0.10, 0.05, 0.01};
  double quantile[3];
  for (int j = 0; j < 3; ++j) quantile[j] = ChiSquareQuantile(1.0 - kLevels[j], nq);
  double best_ll = -std::numeric_limits<double>::infinity();
  double best_tail = std::numeric_limits<double>::infinity();
  double kappa = 0.0;
  Eigen::LLT<Eigen::MatrixXd> llt(nq);
  for (int g = 0; g <= 20; ++g) {
    const double k = g / 20.0;
    const ErrorFit fit = FitModelError(t, tau_hat, gp_var, motion, in_hold, settle, k, *out);
    const Eigen::MatrixXd base = out->noise_cov + fit.model_error;
    double ll = 0.0;
    int64_t above[3] = {0, 0, 0};
    for (Eigen::Index i = 0; i < N; ++i) {
      if (t[i] - t[0] < settle) continue;
      Eigen::MatrixXd S = base;
      S.diagonal() += k * gp_var.row(i).transpose();
      if (motion.cols() > 0) {
        S.diagonal() += fit.motion_gain *
                        (motion.row(i).transpose() - fit.motion_floor).cwiseMax(0.0);
      }
      llt.compute(S);
      if (llt.info() != Eigen::Success) {
        ll = -std::numeric_limits<double>::infinity();
        break;
      }
      const Eigen::VectorXd e = tau_hat.row(i).transpose();
      const double d2 = llt.matrixL().solve(e).squaredNorm();
      for (int j = 0; j < 3; ++j) above[j] += d2 > quantile[j];
      ll -= 0.5 * (2.0 * llt.matrixLLT().diagonal().array().log().sum() + d2);
    }
    if (!std::isfinite(ll)) continue;
    // Tail mismatch: sum_p log^2(rate_p / p), rates floored at half a sample.
    double tail = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double rate = std::max(double(above[j]), 0.5) / out->samples;
      tail += std::pow(std::log(rate / kLevels[j]), 2);
    }
    const bool better = match_tail
                            ? (tail < best_tail - 1e-12 || (tail <= best_tail + 1e-12 && ll > best_ll))
                            : ll > best_ll;
    if (better) {
      best_ll = ll;
      best_tail = tail;
      kappa = k;
    }
  }
  out->tail_mismatch = best_tail;
  return kappa;
}

}  // namespace

CovarianceCalibration CalibrateTauCovariance(const Eigen::VectorXd& t, const Eigen::MatrixXd& u,
                                             const Eigen::MatrixXd& tau_hat,
                                             const Eigen::MatrixXd& gp_var, double gamma,
                                             const CovarianceCalibrationOptions& options,
                                             const Eigen::MatrixXd& motion) {
  const CalibrationTimes times = CheckCalibrationInputs(t, u, tau_hat, gp_var, gamma, options);
  if (motion.cols() > 0 && (motion.cols() != 2 || motion.rows() != t.size())) {
    throw InputError("", 0, "motion", "expected " + std::to_string(t.size()) + "x2 features");
  }
  const bool has_gp = gp_var.cols() > 0;
  CovarianceCalibration out;
  CalcSecondMoment(t, tau_hat, gp_var, has_gp, times.settle, &out);
  std::vector<bool> in_hold;
  CalcNoiseCovariance(t, u, tau_hat, times, options.u_tolerance, &out, &in_hold);
  if (motion.cols() > 0) CheckMotion(t, in_hold, times, options, &out);
  double kappa = 0.0;
  if (has_gp && out.mean_gp_cov.trace() > 0.0) {
    kappa = ChooseGpVarianceScale(t, tau_hat, gp_var, motion, in_hold, times.settle,
                                  options.match_tail, &out);
  }
  const ErrorFit fit =
      FitModelError(t, tau_hat, gp_var, motion, in_hold, times.settle, kappa, out);
  out.model.model_error = fit.model_error;
  out.model.motion_gain = fit.motion_gain;
  out.model.motion_floor = fit.motion_floor;
  out.clipped_trace = fit.clipped;
  out.model.gamma = gamma;
  out.model.noise_intensity = 2.0 * out.noise_cov / gamma;
  out.model.use_gp_variance = has_gp;
  out.model.gp_variance_scale = kappa;
  return out;
}

std::string HoldRequirementText(const CovarianceCalibration& c) {
  std::ostringstream m;
  m << c.windows << " of " << c.holds << " holds (u within " << c.u_tolerance
    << " of its value at the hold's start) calibrated the noise term; at gamma = "
    << c.model.gamma << " 1/s a hold must last " << c.hold_settle_time + c.min_window
    << " s: " << c.hold_settle_time << " s of settling (5 / gamma, --calibration_settle) and a "
    << c.min_window << " s window (4 / gamma, --calibration_min_window); the longest hold "
    << "lasted " << c.longest_hold << " s; the " << c.holds - c.windows << " short holds had "
    << c.short_hold_time << " s settled, the windows " << c.window_time << " s";
  return m.str();
}

std::string CalibrationHoldWarning(const CovarianceCalibration& c) {
  if (c.windows >= 2 && c.short_hold_time <= c.window_time) return "";
  return HoldRequirementText(c) +
         (c.windows < 2 ? " (fewer than 2 windows: a noise term from one posture)" : "") +
         ". Record longer holds, or shorten --calibration_settle / --calibration_min_window";
}

Eigen::Matrix3d CalcForceCovariance(CartesianForceMapper* mapper, const Eigen::VectorXd& q,
                                    int segment, double s, const Eigen::MatrixXd& cov_tau) {
  ForceCovarianceWorkspace ws;
  return CalcForceCovariance(mapper, q, segment, s, cov_tau, &ws);
}

Eigen::Matrix3d CalcForceCovariance(CartesianForceMapper* mapper, const Eigen::VectorXd& q,
                                    int segment, double s, const Eigen::MatrixXd& cov_tau,
                                    ForceCovarianceWorkspace* ws) {
  const Eigen::Index nq = q.size();
  CHECK(cov_tau.rows() == nq && cov_tau.cols() == nq) << "cov_tau: expected " << nq << "x" << nq;
  ws->P.resize(3, nq);
  ws->e.setZero(nq);
  for (Eigen::Index j = 0; j < nq; ++j) {
    ws->e[j] = 1.0;
    ws->P.col(j) = mapper->Map(q, ws->e, segment, s).force;
    ws->e[j] = 0.0;
  }
  // Sigma_f = P Sigma_tau P^T
  ws->P_cov.noalias() = ws->P * cov_tau;
  Eigen::Matrix3d cov;
  cov.noalias() = ws->P_cov * ws->P.transpose();
  return 0.5 * (cov + cov.transpose());
}

double CalcNees(const Eigen::VectorXd& error, const Eigen::MatrixXd& cov) {
  CHECK(cov.rows() == error.size() && cov.cols() == error.size()) << "NEES sizes";
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  CHECK(llt.info() == Eigen::Success) << "NEES: covariance not positive definite";
  return llt.matrixL().solve(error).squaredNorm();
}

}  // namespace softdob
