#include "estimation/algorithm1.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "problems/errors.h"

namespace softdob {

bool Algorithm1Options::IsValid(std::string* error) const {
  if (!(qhat_dot_threshold > 0) || !std::isfinite(qhat_dot_threshold)) {
    *error = "qhat_dot_threshold must be positive and finite";
    return false;
  }
  if (!(dwell_time >= 0) || !std::isfinite(dwell_time)) {
    *error = "dwell_time must be >= 0 and finite";
    return false;
  }
  if (!(qhat_dot_filter_time >= 0) || !std::isfinite(qhat_dot_filter_time)) {
    *error = "qhat_dot_filter_time must be >= 0 and finite";
    return false;
  }
  if (!(u_tolerance >= 0) || !std::isfinite(u_tolerance)) {
    *error = "u_tolerance must be >= 0 and finite";
    return false;
  }
  if (max_appends_per_hold < 1) {
    *error = "max_appends_per_hold must be >= 1";
    return false;
  }
  if (initial_fit_samples < 2) {
    *error = "initial_fit_samples must be >= 2";
    return false;
  }
  if (!inputs.IsValid(error)) return false;
  for (double sd : q_noise_sd) {
    if (!(sd >= 0.0) || !std::isfinite(sd)) {
      *error = "q_noise_sd must be >= 0 and finite";
      return false;
    }
  }
  if (!(length_scale_noise_factor > 0.0) || !std::isfinite(length_scale_noise_factor)) {
    *error = "length_scale_noise_factor must be positive and finite";
    return false;
  }
  return gp.IsValid(error);
}

namespace {

// options.gp with the floors of Algorithm1Options::q_noise_sd (algorithm1.h).
learning::GpOptions WithNoisePriors(const Model& model, double gamma0, const Algorithm1Options& o) {
  learning::GpOptions gp = o.gp;
  if (o.q_noise_sd.empty()) return gp;
  const int nq = model.nq(), nu = model.nu();
  const Eigen::Map<const Eigen::VectorXd> sd(o.q_noise_sd.data(), nq);
  if (o.inputs.input != GpInput::kU) {
    gp.fit.min_length_scales.assign(o.inputs.InputDim(nq, nu), 0.0);
    for (int i = 0; i < nq; ++i) gp.fit.min_length_scales[i] = o.length_scale_noise_factor * sd[i];
  }
  const Eigen::MatrixXd S = gamma0 * gamma0 * model.damping * sd.array().square().matrix().asDiagonal() *
                            model.damping.transpose();
  const Eigen::VectorXd floors = S.diagonal();  // (a Diagonal's data() is not contiguous)
  gp.min_noise_variances.assign(floors.data(), floors.data() + nq);
  return gp;
}

}  // namespace

std::vector<double> EstimateWhiteNoiseSd(const Eigen::MatrixXd& x) {
  CHECK_GE(x.rows(), 3) << "EstimateWhiteNoiseSd needs >= 3 samples";
  std::vector<double> sd(x.cols());
  std::vector<double> d(x.rows() - 2);
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index k = 1; k + 1 < x.rows(); ++k) {
      d[k - 1] = x(k + 1, j) - 2.0 * x(k, j) + x(k - 1, j);
    }
    auto mid = d.begin() + d.size() / 2;
    std::nth_element(d.begin(), mid, d.end());
    const double med = *mid;
    for (double& v : d) v = std::abs(v - med);
    std::nth_element(d.begin(), mid, d.end());
    sd[j] = 1.4826 * *mid / std::sqrt(6.0);
  }
  return sd;
}

Algorithm1Trainer::Algorithm1Trainer(const Model& model, double gamma0,
                                     const Algorithm1Options& options,
                                     std::shared_ptr<learning::MultiOutputGp> gp)
    : model_(model), options_(options), gp_(std::move(gp)) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("", 0, "algorithm 1 options", error);
  if (!options_.q_noise_sd.empty() && static_cast<int>(options_.q_noise_sd.size()) != model.nq()) {
    throw InputError("", 0, "algorithm 1 options",
                     "q_noise_sd: " + std::to_string(options_.q_noise_sd.size()) + " values, expected nq = " +
                         std::to_string(model.nq()));
  }
  if (gp_ == nullptr) gp_ = std::make_shared<learning::MultiOutputGp>(WithNoisePriors(model, gamma0, options_));
  correction_ = std::make_shared<GpCorrection>(gp_, model.nq(), model.nu(), options_.inputs);
  observer_ = MakeLearnedConstantGainObserver(model, gamma0, correction_);
  u_hold_.setZero(model.nu());
}

UpdateStatus Algorithm1Trainer::Reset(double t0, const Eigen::VectorXd& q0,
                                      const Eigen::VectorXd& u0) {
  last_status_ = observer_->Reset(t0, q0, u0);
  in_window_ = false;
  quiet_ = false;
  ++hold_index_;  // u_hold_ restarts at u0
  steady_ = false;
  appends_this_hold_ = 0;
  u_hold_ = u0;
  qhat_dot_filtered_ = observer_->estimate().qhat_dot;
  t_last_ = t0;
  return last_status_;
}

TrainerEvent Algorithm1Trainer::Update(double t, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& u) {
  last_status_ = observer_->Update(t, q, u);
  if (last_status_ != UpdateStatus::kOk) return TrainerEvent::kRejected;
  const Estimate& est = observer_->estimate();
  // Low-pass of qhat' (exact for a held input): f += (1 - e^{-dt/T}) (qhat' - f).
  if (options_.qhat_dot_filter_time > 0) {
    const double a = 1.0 - std::exp(-(t - t_last_) / options_.qhat_dot_filter_time);
    qhat_dot_filtered_ += a * (est.qhat_dot - qhat_dot_filtered_);
  } else {
    qhat_dot_filtered_ = est.qhat_dot;
  }
  t_last_ = t;
  // A change of u beyond the tolerance starts a new hold.
  const bool u_held = (u - u_hold_).lpNorm<Eigen::Infinity>() <= options_.u_tolerance;
  if (!u_held) {
    u_hold_ = u;
    appends_this_hold_ = 0;
    in_window_ = false;
    ++hold_index_;
  }
  // Algorithm 1, line 5 (as intended): ||qhat'|| < eps with u constant, for dwell_time.
  const bool quiet = u_held && qhat_dot_filtered_.norm() < options_.qhat_dot_threshold;
  quiet_ = quiet;
  if (!quiet) {
    in_window_ = false;
    steady_ = false;
    return TrainerEvent::kNone;
  }
  if (!in_window_) {
    in_window_ = true;
    window_start_ = t;
  }
  steady_ = t - window_start_ >= options_.dwell_time;
  if (!steady_ || !training_ || appends_this_hold_ >= options_.max_appends_per_hold) {
    return TrainerEvent::kNone;
  }
  // Append {q, tau_hat + Psi_hat(q)}.
  TrainingSample s;
  s.t = t;
  s.q = q;
  s.u = u;
  options_.inputs.MakeInput(q, u, &s.x);
  correction_->Calc(q, u, &psi_);
  s.y = est.tau_hat + psi_;
  samples_.push_back(s);
  ++appends_this_hold_;
  in_window_ = false;  // the next sample of this hold needs another dwell
  TrainerEvent event = TrainerEvent::kAppended;
  if (gp_->conditioned()) {
    gp_->Append(s.x, s.y);
  } else if (static_cast<int>(samples_.size()) >= options_.initial_fit_samples) {
    Refit();
    event = TrainerEvent::kFitted;
  }
  return event;
}

bool Algorithm1Trainer::Refit(learning::MultiOutputFitSummary* summary) {
  learning::MultiOutputFitSummary s;
  if (gp_->conditioned()) {
    s = gp_->Refit();
  } else {
    if (samples_.size() < 2) return false;
    const int n = static_cast<int>(samples_.size());
    Eigen::MatrixXd X(n, samples_[0].x.size()), Y(n, samples_[0].y.size());
    for (int i = 0; i < n; ++i) {
      X.row(i) = samples_[i].x.transpose();
      Y.row(i) = samples_[i].y.transpose();
    }
    s = gp_->Fit(X, Y);
  }
  if (summary != nullptr) *summary = s;
  return s.success();
}

namespace {

// Per hold (rows with one hold index): what the steady-state test saw, and why no sample.
std::vector<HoldDiagnostic> DiagnoseHolds(const Eigen::VectorXd& t, const std::vector<int>& hold,
                                          const std::vector<double>& qd_norm,
                                          const std::vector<bool>& quiet,
                                          const std::vector<bool>& evaluated,
                                          const std::vector<int>& sample_rows,
                                          const Algorithm1Options& o) {
  std::vector<HoldDiagnostic> out;
  const size_t n = hold.size();
  for (size_t k0 = 0; k0 < n;) {
    size_t k1 = k0;
    while (k1 < n && hold[k1] == hold[k0]) ++k1;
    HoldDiagnostic d;
    d.t_start = t[k0];
    d.t_end = t[k1 - 1];
    d.qhat_dot_end = qd_norm[k1 - 1];
    d.qhat_dot_min = std::numeric_limits<double>::infinity();  // over the rows the test saw
    for (size_t k = k0; k < k1; ++k) {
      if (evaluated[k]) d.qhat_dot_min = std::min(d.qhat_dot_min, qd_norm[k]);
    }
    for (int row : sample_rows) d.appended += row >= static_cast<int>(k0) && row < static_cast<int>(k1);
    double run_start = -1.0;
    for (size_t k = k0; k < k1; ++k) {
      if (!quiet[k]) {
        run_start = -1.0;
        continue;
      }
      if (run_start < 0) run_start = t[k];
      d.longest_quiet = std::max(d.longest_quiet, t[k] - run_start);
    }
    std::ostringstream why;
    if (d.appended > 0) {
      why << "steady";
    } else if (d.t_end - d.t_start < o.dwell_time) {
      why << "shorter than the dwell (" << d.t_end - d.t_start << " s < " << o.dwell_time << " s)";
    } else if (d.qhat_dot_min >= o.qhat_dot_threshold) {
      why << "||qhat'|| never below eps (min " << d.qhat_dot_min << " m/s >= " << o.qhat_dot_threshold << ")";
    } else {
      why << "quiet for at most " << d.longest_quiet << " s < the dwell " << o.dwell_time << " s";
    }
    d.reason = why.str();
    out.push_back(d);
    k0 = k1;
  }
  return out;
}

}  // namespace

SteadyStateThreshold SteadyStateThresholdFromData(const Model& model, double gamma0,
                                                  const Algorithm1Options& options,
                                                  const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
                                                  const Eigen::MatrixXd& u) {
  CHECK_EQ(q.rows(), t.size());
  CHECK_EQ(u.rows(), t.size());
  Algorithm1Trainer trainer(model, gamma0, options);
  trainer.set_training(false);
  std::vector<double> norms;
  double t_reset = 0.0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const Eigen::VectorXd qk = q.row(k).transpose(), uk = u.row(k).transpose();
    if (k == 0 || !trainer.observer()->is_reset()) {
      trainer.Reset(t[k], qk, uk);
      t_reset = t[k];
      continue;
    }
    trainer.Update(t[k], qk, uk);
    if (trainer.last_status() == UpdateStatus::kOk && t[k] - t_reset >= 5.0 / gamma0) {
      norms.push_back(trainer.qhat_dot_norm());
    }
  }
  SteadyStateThreshold s;
  s.rows = static_cast<int>(norms.size());
  if (s.rows < 10) {
    throw InputError("", 0, "eps",
                     "the steady-state threshold from the data needs >= 10 rows after the "
                     "observer's first 5 / gamma0 = " + std::to_string(5.0 / gamma0) +
                         " s, the log has " + std::to_string(s.rows) + "; give --eps");
  }
  auto percentile = [&](double p) {
    const size_t i = std::min(norms.size() - 1, static_cast<size_t>(p * (norms.size() - 1)));
    std::nth_element(norms.begin(), norms.begin() + i, norms.end());
    return norms[i];
  };
  s.rest = percentile(0.5);
  s.motion = percentile(0.99);
  s.eps = kSteadyStateRestMultiple * s.rest;
  s.separated = s.eps < 0.5 * s.motion;
  return s;
}

TrainingResult RunAlgorithm1(Algorithm1Trainer* trainer, const Eigen::VectorXd& t,
                             const Eigen::MatrixXd& q, const Eigen::MatrixXd& u) {
  const Eigen::Index n = t.size();
  CHECK_EQ(q.rows(), n);
  CHECK_EQ(u.rows(), n);
  TrainingResult r;
  const int nq = static_cast<int>(q.cols());
  r.estimates.t = t;
  r.estimates.tau_hat.setZero(n, nq);
  r.estimates.qhat.setZero(n, nq);
  r.estimates.gamma.setZero(n);
  r.estimates.correction.setZero(n);
  r.estimates.status.assign(n, UpdateStatus::kOk);
  r.steady.setZero(n);
  if (n == 0) return r;
  std::vector<int> hold(n);
  std::vector<double> qd_norm(n);
  std::vector<bool> quiet(n), evaluated(n);  // evaluated: a row the steady-state test saw
  const size_t before = trainer->samples().size();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::VectorXd qk = q.row(k).transpose(), uk = u.row(k).transpose();
    UpdateStatus st;
    const bool reset_row = k == 0 || !trainer->observer()->is_reset();
    if (reset_row) {
      st = trainer->Reset(t[k], qk, uk);
    } else {
      trainer->Update(t[k], qk, uk);
      st = trainer->last_status();
      const size_t now = trainer->samples().size();
      while (before + r.sample_rows.size() < now) r.sample_rows.push_back(static_cast<int>(k));
    }
    r.estimates.status[k] = st;
    if (st != UpdateStatus::kOk) ++r.rejected;
    const Estimate& e = trainer->estimate();
    r.estimates.tau_hat.row(k) = e.tau_hat.transpose();
    r.estimates.qhat.row(k) = e.qhat.transpose();
    r.estimates.gamma[k] = e.gamma;
    r.estimates.correction[k] = e.correction;
    r.steady[k] = trainer->at_steady_state() ? 1 : 0;
    hold[k] = trainer->hold_index();
    qd_norm[k] = trainer->qhat_dot_norm();
    evaluated[k] = !reset_row;
    quiet[k] = evaluated[k] && trainer->quiet();
  }
  r.estimates.rejected = r.rejected;
  r.holds = DiagnoseHolds(t, hold, qd_norm, quiet, evaluated, r.sample_rows, trainer->options());
  r.samples.assign(trainer->samples().begin() + static_cast<long>(before), trainer->samples().end());
  return r;
}

}  // namespace softdob
