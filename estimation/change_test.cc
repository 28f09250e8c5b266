#include "estimation/change_test.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace softdob {

int OnsetWindows(const DetectorOptions& o) {
  const int n0 = std::max(1, static_cast<int>(std::lround(o.min_window / o.block)));
  int count = 0;
  for (int n = n0; n * o.block <= o.max_window + 1e-9; n *= 2) ++count;
  return count;
}

double UnionBoundThreshold(const DetectorOptions& o, int nq) {
  // Per block and window, rate x block / (60 x windows).
  const double p = o.false_event_rate * o.block / (60.0 * OnsetWindows(o));
  return ChiSquareQuantile(1.0 - std::min(p, 0.5), nq);
}

double WhiteNoiseWeight(double a, double nw, double nr) {
  const double b = 1.0 / ((1.0 - a) * (1.0 - a));
  return b * (1.0 / (nw * nw) + std::pow(a / nw + 1.0 / nr, 2) + a * a / (nr * nr)) + (nw - 1.0) / (nw * nw) +
         (nr - 1.0) / (nr * nr);
}

ChangeTest::ChangeTest(int nq, const DetectorOptions& options) : nq_(nq), o_(options) {
  CHECK_GE(nq, 1);
  std::string error;
  CHECK(o_.IsValid(&error)) << error;
  const double eps = 1e-9;
  const int n0 = std::max(1, static_cast<int>(std::lround(o_.min_window / o_.block)));
  for (int n = n0; n * o_.block <= o_.max_window + eps; n *= 2) window_blocks_.push_back(n);
  reference_blocks_ = std::max(1, static_cast<int>(std::lround(o_.reference_window / o_.block)));
  min_reference_blocks_ =
      std::clamp(static_cast<int>(std::lround(o_.min_reference / o_.block)), 1, reference_blocks_);
  capacity_ = window_blocks_.back() + reference_blocks_ + 2;
  sum_l_.setZero(nq_, capacity_);
  for (Eigen::VectorXd* v : {&sum_c_, &count_, &t0_}) v->setZero(capacity_);
  changed_.assign(capacity_, false);
  for (Eigen::VectorXd* v : {&cur_l_, &tau_last_, &mu_, &base_, &diff_, &v_}) v->setZero(nq_);
  for (Sums* x : {&sw_, &sr_, &sb_}) x->l.setZero(nq_);
  for (Eigen::MatrixXd* m : {&w_, &d_, &c_}) m->setZero(nq_, nq_);
  has_model_ = o_.load_model.size() > 0;
  if (has_model_) {
    CHECK(o_.load_model.rows() == nq_ && o_.load_model.cols() == 1) << "load_model: nq x 1";
    d_.diagonal() = o_.load_model.col(0);
  }
  llt_.compute(Eigen::MatrixXd::Identity(nq_, nq_));
  has_white_ = o_.white_noise.size() > 0;
  if (has_white_) CHECK_EQ(o_.white_noise.size(), nq_) << "white_noise";
  if (o_.change_threshold > 0.0) {
    threshold_ = o_.change_threshold;
  } else {
    threshold_ = UnionBoundThreshold(o_, nq_);
  }
  motion_threshold_ = o_.change_threshold_motion > 0.0 ? o_.change_threshold_motion : threshold_;
  u_last_.setZero(o_.inputs);
  pending_.peak_tau.setZero(nq_);
  pending_.peak_q.setZero(nq_);
  pending_.tau_before.setZero(nq_);
  pending_.peak_cov.setZero(nq_, nq_);
  Reset();
}

void ChangeTest::Reset() {
  events_.clear();
  newest_ = -1;
  closed_ = 0;
  cur_l_.setZero();
  cur_c_ = 0.0;
  cur_n_ = 0;
  cur_changed_ = false;
  samples_per_block_ = 0;
  started_ = false;
  ref_from_ = -std::numeric_limits<double>::infinity();
  last_input_change_ = -std::numeric_limits<double>::infinity();
  moving_ = false;
  contact_ = false;
  cusum_ = 0.0;
}

void ChangeTest::Step(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u, const Eigen::VectorXd& tau_hat,
                      const Eigen::MatrixXd& cov, const Eigen::MatrixXd& noise_cov, double gamma, double d2,
                      DetectorSample* out) {
  out->in_contact = contact_;
  out->release_statistic = contact_ ? cusum_ : 0.0;
  // The peak is kept within the held part (t_end is the last block with S = 0).
  if (contact_ && cusum_ == 0.0) UpdatePeak(t, q, tau_hat, cov, d2);
  if (started_ && o_.inputs > 0 &&
      (u - u_last_).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + u.cwiseAbs().maxCoeff())) {
    last_input_change_ = t;
    cur_changed_ = true;
  }
  if (o_.inputs > 0) u_last_ = u;
  // A log's start counts as a change of u (the arm may still settle); the load needs no
  // converged observer, so the reference may start motion_settle later.
  if (!started_) {
    last_input_change_ = t;
    ref_from_ = t + o_.motion_settle;
  }
  moving_ = t - last_input_change_ < o_.motion_settle;
  if (started_) {
    const double a = std::exp(-gamma * (t - t_last_));
    if (cur_n_ == 0) cur_t0_ = t_last_;
    // l over the step (t_last, t]; the first sample of a log has no step.
    cur_l_.noalias() += (tau_hat - a * tau_last_) / (1.0 - a);
    cur_c_ += (1.0 + a) / (1.0 - a);
    ++cur_n_;
    step_ = t - t_last_;
    if (samples_per_block_ == 0) {
      samples_per_block_ = std::max(1, static_cast<int>(std::lround(o_.block / (t - t_last_))));
    }
    if (cur_n_ >= samples_per_block_) CloseBlock(t, cov, noise_cov, gamma, out);
  }
  started_ = true;
  t_last_ = t;
  tau_last_ = tau_hat;
  if (contact_ && !events_.empty()) {
    events_.back().t_end = t;
    events_.back().t_hold_end = t;
  }
  out->in_contact = contact_;
}

void ChangeTest::CloseBlock(double t, const Eigen::MatrixXd& cov, const Eigen::MatrixXd& noise_cov,
                            double gamma, DetectorSample* out) {
  newest_ = (newest_ + 1) % capacity_;
  sum_l_.col(newest_) = cur_l_;
  sum_c_[newest_] = cur_c_;
  changed_[newest_] = cur_changed_;
  count_[newest_] = cur_n_;
  t0_[newest_] = cur_t0_;
  ++closed_;
  cur_l_.setZero();
  cur_c_ = 0.0;
  cur_n_ = 0;
  cur_changed_ = false;
  a_ = std::exp(-gamma * step_);
  w_ = noise_cov;               // gamma W / 2: l's noise per sample is c_k times this
  // The model part: the calibrated load model, or what the bias can change by between two
  // windows (2 (Sigma - gamma W / 2) at this sample) without one.
  if (!has_model_) d_ = 2.0 * (cov - noise_cov);
  if (contact_) {
    TestRelease(t, out);
  } else {
    TestOnset(t, out);
  }
}

int ChangeTest::SumBlocks(int skip, int count, Sums* s) const {
  s->l.setZero();
  s->c = s->n = 0.0;
  int used = 0;
  for (int k = skip; k < skip + count && k < std::min(closed_, capacity_); ++k) {
    const int i = ((newest_ - k) % capacity_ + capacity_) % capacity_;
    if (t0_[i] < ref_from_ || changed_[i]) break;  // windows of constant u only
    s->l += sum_l_.col(i);
    s->c += sum_c_[i];
    s->n += count_[i];
    ++used;
  }
  return used;
}

void ChangeTest::TestOnset(double t, DetectorSample* out) {
  double best = 0.0, best_start = t, best_rc = 0.0, best_re = 0.0;
  for (int n : window_blocks_) {
    if (SumBlocks(0, n, &sw_) < n) break;
    if (SumBlocks(n, reference_blocks_, &sr_) < min_reference_blocks_) break;
    const double nw = sw_.n, nr = sr_.n;
    diff_ = sw_.l / nw - sr_.l / nr;
    c_ = (sw_.c / (nw * nw) + sr_.c / (nr * nr)) * w_;
    if (has_white_) c_.diagonal() += WhiteNoiseWeight(a_, nw, nr) * o_.white_noise;
    if (rows_ && !moving_) rows_->push_back(diff_.array().square() - c_.diagonal().array());
    c_ += d_;
    llt_.compute(c_);
    if (llt_.info() != Eigen::Success) continue;
    v_ = llt_.solve(diff_);
    const double z = diff_.dot(v_);
    if (z > best) {
      best = z;
      best_start = t0_[((newest_ - (n - 1)) % capacity_ + capacity_) % capacity_];
      mu_ = diff_;
      base_ = sr_.l / nr;
      best_rc = sr_.c / (nr * nr);
      best_re = ((1.0 + a_ * a_) / ((1.0 - a_) * (1.0 - a_)) + nr - 1.0) / (nr * nr);
    }
  }
  out->change_statistic = best;
  if (best > (moving_ ? motion_threshold_ : threshold_)) {
    base_e_ = best_re;
    Declare(t, best_start, mu_, base_, best_rc);
    out->event_declared = true;
    out->in_contact = true;
  }
}

void ChangeTest::Declare(double t, double t_start, const Eigen::VectorXd& level, const Eigen::VectorXd& base,
                         double base_c) {
  contact_ = true;
  mu_ = level;
  base_ = base;
  base_c_ = base_c;
  cusum_ = 0.0;
  last_zero_ = t;
  ContactEvent e = pending_;
  e.t_start = t_start;
  e.t_detect = t;
  e.t_end = e.t_hold_end = e.t_peak = t;
  e.open = true;
  e.end_reason = EventEnd::kOpen;
  e.peak_statistic = -1.0;
  e.max_tau_norm = 0.0;
  e.t_before = t_start;
  e.decay_to_peak = 0.0;  // the baseline is the load's (base), not tau_hat's decay
  events_.push_back(std::move(e));
}

void ChangeTest::TestRelease(double t, DetectorSample* out) {
  SumBlocks(0, 1, &sb_);
  const double nb = sb_.n;
  diff_ = sb_.l / nb - base_;
  c_ = (sb_.c / (nb * nb) + base_c_) * w_ + d_;
  if (has_white_) {
    const double b = (1.0 + a_ * a_) / ((1.0 - a_) * (1.0 - a_));
    c_.diagonal() += ((b + nb - 1.0) / (nb * nb) + base_e_) * o_.white_noise;
  }
  llt_.compute(c_);
  if (llt_.info() == Eigen::Success) {
    v_ = llt_.solve(mu_);
    cusum_ = std::max(0.0, cusum_ + v_.dot(0.5 * mu_ - diff_));
  }
  if (cusum_ == 0.0) {
    last_zero_ = t;
    const double w = std::min(1.0, o_.block / o_.level_time);
    mu_ += w * (diff_ - mu_);
  }
  out->release_statistic = cusum_;
  const bool too_long = t - events_.back().t_start > o_.max_event_duration;
  if (too_long) last_zero_ = t;
  if (cusum_ > o_.release_threshold || too_long) {
    ContactEvent& e = events_.back();
    // The peak's sample may lie in the block that started the run (within one block).
    e.t_end = e.t_hold_end = std::max(last_zero_, e.t_peak);
    e.open = false;
    e.end_reason = too_long ? EventEnd::kBelowOff : EventEnd::kLoad;
    contact_ = false;
    cusum_ = 0.0;
    // The arm springs back after a release as after a step of u: motion for motion_settle,
    // and the next onset's reference starts after it (not in the transient).
    ref_from_ = e.t_end + o_.motion_settle;
    last_input_change_ = std::max(last_input_change_, t);
    out->event_ended = true;
    out->in_contact = false;
  }
}

void ChangeTest::UpdatePeak(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat,
                            const Eigen::MatrixXd& cov, double d2) {
  ContactEvent& e = events_.back();
  e.max_tau_norm = std::max(e.max_tau_norm, tau_hat.norm());
  if (d2 <= e.peak_statistic) return;
  e.peak_statistic = d2;
  e.t_peak = t;
  e.peak_tau = tau_hat;
  e.peak_cov = cov;
  e.peak_q = q;
  e.peak_tau_norm = tau_hat.norm();
}

void ChangeTest::Finish() {
  if (contact_ && !events_.empty()) {
    ContactEvent& e = events_.back();
    e.t_end = e.t_hold_end = t_last_;
    e.open = false;
    e.end_reason = EventEnd::kLogEnd;
  }
  contact_ = false;
}

// ---- Calibration -----------------------------------------------------------------------

namespace {

// Events of the change test at `threshold` on the trace after t_from (at rest and in
// motion, by the detection sample); *max_g (optional) the largest onset statistic seen;
// rows (optional) collects the onset comparisons.
std::pair<int, int> CountEvents(const DetectorTrace& trace, DetectorOptions o, double threshold,
                                double t_from, double* max_g, std::vector<Eigen::VectorXd>* rows = nullptr) {
  o.change_threshold = threshold;
  o.inputs = static_cast<int>(trace.u.cols());
  const int nq = static_cast<int>(trace.tau_hat.cols());
  ChangeTest test(nq, o);
  bool collecting = false;
  Eigen::VectorXd q(nq), u(trace.u.cols()), tau(nq);
  Eigen::MatrixXd noise(nq, nq);
  double g = 0.0;
  std::pair<int, int> events{0, 0};
  for (size_t k = 0; k < trace.t.size(); ++k) {
    DetectorSample s;
    q = trace.q.row(k).transpose();
    u = trace.u.row(k).transpose();
    tau = trace.tau_hat.row(k).transpose();
    noise = (0.5 * trace.gamma[k]) * trace.noise_intensity;
    if (rows && !collecting && trace.t[k] >= t_from) {
      test.CollectRows(rows);
      collecting = true;
    }
    test.Step(trace.t[k], q, u, tau, trace.cov[k], noise, trace.gamma[k], 0.0, &s);
    if (trace.t[k] < t_from) continue;
    g = std::max(g, s.change_statistic);
    if (s.event_declared) ++(test.moving() ? events.second : events.first);
  }
  if (max_g) *max_g = g;
  return events;
}

// The threshold of one regime (ChangeCalibration::ThresholdFor's rule).
double TailThreshold(const std::vector<double>& thresholds, const std::vector<int>& counts, double minutes,
                     double rate, bool* extrapolated) {
  const double target = rate * minutes;
  // The tail: from the largest count on (below it, events merge and the count falls).
  const size_t first = std::max_element(counts.begin(), counts.end()) - counts.begin();
  if (target >= 1.0) {
    for (size_t i = first; i < counts.size(); ++i) {
      if (counts[i] > target) continue;
      if (i == first) return thresholds[i];
      // Log-linear between the grid points around the target (a count of 0 as 0.5).
      const double c0 = counts[i - 1], c1 = std::max(double(counts[i]), 0.5);
      const double w = std::clamp((std::log(c0) - std::log(target)) / (std::log(c0) - std::log(c1)), 0.0, 1.0);
      return thresholds[i - 1] + w * (thresholds[i] - thresholds[i - 1]);
    }
  }
  *extrapolated = true;
  // Below one event: log count = a - h / beta, least squares over the tail's counted points.
  double sh = 0, sy = 0, shh = 0, shy = 0;
  int n = 0;
  double last_h = thresholds[first], last_c = std::max(counts[first], 1);
  for (size_t i = first; i < counts.size(); ++i) {
    if (counts[i] < 1) continue;
    last_h = thresholds[i];
    last_c = counts[i];
    const double y = std::log(double(counts[i]));
    sh += thresholds[i];
    sy += y;
    shh += thresholds[i] * thresholds[i];
    shy += thresholds[i] * y;
    ++n;
  }
  const double den = n * shh - sh * sh;
  if (n >= 2 && den > 0.0) {
    const double slope = (n * shy - sh * sy) / den;  // -1 / beta
    if (slope < 0.0) return std::max(last_h, (std::log(target) - (sy - slope * sh) / n) / slope);
  }
  // Too few counts to fit: a chi-square tail's beta (2), from the largest counted threshold.
  return last_h + 2.0 * std::log(std::max(1.0, last_c / target));
}

}  // namespace

Eigen::MatrixXd FitLoadModel(const std::vector<Eigen::VectorXd>& excess, int nq) {
  Eigen::MatrixXd model = Eigen::MatrixXd::Zero(nq, 1);
  if (excess.size() < 10) return model;
  for (const Eigen::VectorXd& e : excess) model.col(0) += e;
  model.col(0) = (model.col(0) / double(excess.size())).cwiseMax(0.0);
  return model;
}

ChangeCalibration CalibrateChangeThreshold(const DetectorTrace& trace, const DetectorOptions& options,
                                           double t_from, int points) {
  CHECK_GE(points, 2);
  CHECK(!trace.t.empty());
  const int nq = static_cast<int>(trace.tau_hat.cols());
  ChangeCalibration c;
  DetectorOptions o = options;
  o.white_noise = EstimateWhiteNoise(trace);
  c.white_noise = o.white_noise;
  c.block = options.block;
  c.min_window = options.min_window;
  c.max_window = options.max_window;
  c.reference_window = options.reference_window;
  c.min_reference = options.min_reference;
  c.release_threshold = options.release_threshold;
  c.level_time = options.level_time;
  c.motion_settle = options.motion_settle;
  {
    // The regimes' minutes by the test's own motion flag.
    DetectorOptions flag = o;
    flag.inputs = static_cast<int>(trace.u.cols());
    ChangeTest test(nq, flag);
    DetectorSample s;
    for (size_t k = 0; k < trace.t.size(); ++k) {
      test.Step(trace.t[k], trace.q.row(k).transpose(), trace.u.row(k).transpose(), trace.tau_hat.row(k).transpose(),
                trace.cov[k], (0.5 * trace.gamma[k]) * trace.noise_intensity, trace.gamma[k], 0.0, &s);
      if (k > 0 && trace.t[k] >= t_from) {
        (test.moving() ? c.motion_minutes : c.minutes) += (trace.t[k] - trace.t[k - 1]) / 60.0;
      }
    }
  }
  std::vector<Eigen::VectorXd> rows;
  (void)CountEvents(trace, o, std::numeric_limits<double>::max(), t_from, nullptr, &rows);
  o.load_model = FitLoadModel(rows, nq);
  c.load_model = o.load_model;
  c.inputs = static_cast<int>(trace.u.cols());
  double max_g = 0.0;
  (void)CountEvents(trace, o, std::numeric_limits<double>::max(), t_from, &max_g);
  const double lo = ChiSquareQuantile(0.9, nq);
  const double hi = std::max(3.0 * max_g, 2.0 * lo);
  for (int i = 0; i < points; ++i) {
    const double h = lo * std::pow(hi / lo, double(i) / (points - 1));
    c.thresholds.push_back(h);
    const std::pair<int, int> n = CountEvents(trace, o, h, t_from, nullptr);
    c.counts.push_back(n.first);
    c.motion_counts.push_back(n.second);
  }
  return c;
}

bool ChangeCalibration::Matches(const DetectorOptions& o) const {
  return motion_settle == o.motion_settle && block == o.block && min_window == o.min_window && max_window == o.max_window && reference_window == o.reference_window &&
         min_reference == o.min_reference && release_threshold == o.release_threshold &&
         level_time == o.level_time;
}

Eigen::VectorXd EstimateWhiteNoise(const DetectorTrace& trace) {
  const int nq = static_cast<int>(trace.tau_hat.cols());
  const Eigen::Index n = trace.tau_hat.rows();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(nq);
  if (n < 10) return v;
  std::vector<double> d2(n - 2);
  for (int i = 0; i < nq; ++i) {
    double ou = 0.0;
    for (Eigen::Index k = 2; k < n; ++k) {
      const double d = trace.tau_hat(k, i) - 2.0 * trace.tau_hat(k - 1, i) + trace.tau_hat(k - 2, i);
      d2[k - 2] = d * d;
      const double a = std::exp(-trace.gamma[k] * (trace.t[k] - trace.t[k - 1]));
      ou += 2.0 * (1.0 - a * a) * 0.5 * trace.gamma[k] * trace.noise_intensity(i, i);
    }
    ou /= double(n - 2);
    std::nth_element(d2.begin(), d2.begin() + d2.size() / 2, d2.end());
    // The median of a chi-square(1) is 0.4549 of its mean.
    const double second_moment = d2[d2.size() / 2] / 0.45494;
    v[i] = std::max(0.0, (second_moment - ou) / 6.0);
  }
  return v;
}

std::pair<double, double> ChangeCalibration::ThresholdFor(double rate, bool* extrapolated) const {
  CHECK(rate > 0.0) << "false-event rate must be positive";
  CHECK(!thresholds.empty() && thresholds.size() == counts.size() && motion_counts.size() == counts.size());
  bool ex = false;
  double rest = 0.0, motion = 0.0;
  if (minutes >= 0.1) rest = TailThreshold(thresholds, counts, minutes, rate, &ex);
  if (motion_minutes >= 0.1) motion = TailThreshold(thresholds, motion_counts, motion_minutes, rate, &ex);
  if (rest == 0.0) rest = motion > 0.0 ? motion : thresholds.back();
  if (motion == 0.0) motion = rest;
  if (extrapolated) *extrapolated = ex;
  return {rest, motion};
}

}  // namespace softdob
