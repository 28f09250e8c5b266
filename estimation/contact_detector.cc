#include "estimation/contact_detector.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "estimation/change_test.h"
#include "problems/errors.h"

namespace softdob {
namespace {

constexpr double kEps = 1e-16;
constexpr int kMaxIter = 100000;

// Regularised incomplete gamma, a > 0, x >= 0 (Numerical Recipes 6.2): the lower P(a, x)
// when x < a + 1 (series), else the upper Q(a, x) = 1 - P (continued fraction), each where
// it is accurate; *upper says which.
double RegularisedGamma(double a, double x, bool* upper) {
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  *upper = !(x < a + 1.0);
  if (!*upper) {
    // Series: P = e^-x x^a / Gamma(a + 1) sum_n x^n / ((a + 1) ... (a + n)).
    double ap = a, term = 1.0 / a, sum = term;
    for (int n = 0; n < kMaxIter; ++n) {
      ap += 1.0;
      term *= x / ap;
      sum += term;
      if (std::abs(term) < std::abs(sum) * kEps) break;
    }
    return sum * std::exp(log_prefix);
  }
  // Continued fraction for Q = 1 - P (modified Lentz).
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < kMaxIter; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return std::exp(log_prefix) * h;
}

// P(a, x) (x <= 0: 0).
double RegularisedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  bool upper = false;
  const double v = RegularisedGamma(a, x, &upper);
  return upper ? 1.0 - v : v;
}

}  // namespace

double ChiSquareCdf(double x, int dof) {
  CHECK_GE(dof, 1) << "chi-square dof";
  if (!(x > 0.0)) return 0.0;
  if (std::isinf(x)) return 1.0;
  return RegularisedGammaP(0.5 * dof, 0.5 * x);
}

double ChiSquareSurvival(double x, int dof) {
  CHECK_GE(dof, 1) << "chi-square dof";
  if (!(x > 0.0)) return 1.0;
  if (std::isinf(x)) return 0.0;
  bool upper = false;
  const double v = RegularisedGamma(0.5 * dof, 0.5 * x, &upper);
  return upper ? v : 1.0 - v;
}

double ChiSquareQuantile(double p, int dof) {
  CHECK(p > 0.0 && p < 1.0) << "chi-square quantile: p must be in (0, 1), got " << p;
  CHECK_GE(dof, 1) << "chi-square dof";
  double lo = 0.0, hi = std::max(1.0, 2.0 * dof);
  while (ChiSquareCdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void ChiSquareMeanBand(int dof, int n, double level, double* lo, double* hi) {
  CHECK_GE(n, 1);
  CHECK(level > 0.0 && level < 1.0);
  const int k = dof * n;
  *lo = ChiSquareQuantile(0.5 * level, k) / n;
  *hi = ChiSquareQuantile(1.0 - 0.5 * level, k) / n;
}

bool DetectorOptions::IsValid(std::string* error) const {
  if (!(false_alarm_rate > 0.0 && false_alarm_rate < 0.5)) {
    *error = "false_alarm_rate: must be in (0, 0.5), got " + std::to_string(false_alarm_rate);
    return false;
  }
  if (!(release_rate >= false_alarm_rate && release_rate < 1.0)) {
    *error = "release_rate: must be in [false_alarm_rate, 1), got " + std::to_string(release_rate);
    return false;
  }
  if (!(min_duration >= 0.0) || !std::isfinite(min_duration)) {
    *error = "min_duration: must be >= 0 s and finite, got " + std::to_string(min_duration);
    return false;
  }
  if (!(split_drop >= 0.0 && split_drop < 1.0)) {
    *error = "split_drop: must be in [0, 1), got " + std::to_string(split_drop);
    return false;
  }
  if (!(min_off_duration >= 0.0) || !std::isfinite(min_off_duration)) {
    *error = "min_off_duration: must be >= 0 s and finite, got " +
             std::to_string(min_off_duration);
    return false;
  }
  if (!(load_window > 0.0) || !std::isfinite(load_window)) {
    *error = "load_window: must be > 0 (units of 1/gamma) and finite, got " +
             std::to_string(load_window);
    return false;
  }
  if (!(load_window_blocks >= 2 && load_window_blocks <= 1000)) {
    *error = "load_window_blocks: must be in [2, 1000], got " + std::to_string(load_window_blocks);
    return false;
  }
  if (!(load_end_level > 0.0 && load_end_level <= 0.5)) {
    *error = "load_end_level: must be in (0, 0.5], got " + std::to_string(load_end_level);
    return false;
  }
  if (!(baseline_guard >= 0.0) || !std::isfinite(baseline_guard)) {
    *error = "baseline_guard: must be >= 0 (units of 1/gamma) and finite, got " +
             std::to_string(baseline_guard);
    return false;
  }
  return ChangeOptionsValid(error);
}

bool DetectorOptions::ChangeOptionsValid(std::string* error) const {
  auto fail = [&](const std::string& what, double v) {
    *error = what + ", got " + std::to_string(v);
    return false;
  };
  if (!(false_event_rate > 0.0) || !std::isfinite(false_event_rate)) {
    return fail("false_event_rate: must be > 0 events per minute and finite", false_event_rate);
  }
  if (!(change_threshold >= 0.0) || !std::isfinite(change_threshold)) {
    return fail("change_threshold: must be >= 0 (0: from false_event_rate) and finite", change_threshold);
  }
  if (!(change_threshold_motion >= 0.0) || !std::isfinite(change_threshold_motion)) {
    return fail("change_threshold_motion: must be >= 0 and finite", change_threshold_motion);
  }
  if (!(motion_settle >= 0.0) || !std::isfinite(motion_settle)) {
    return fail("motion_settle: must be >= 0 s and finite", motion_settle);
  }
  if (!(block > 0.0 && block <= 1.0)) return fail("block: must be in (0, 1] s", block);
  if (!(min_window >= block && min_window <= 60.0)) return fail("min_window: must be in [block, 60] s", min_window);
  if (!(max_window >= min_window && max_window <= 60.0)) {
    return fail("max_window: must be in [min_window, 60] s", max_window);
  }
  if (!(reference_window > 0.0 && reference_window <= 60.0)) {
    return fail("reference_window: must be in (0, 60] s", reference_window);
  }
  if (!(min_reference > 0.0 && min_reference <= reference_window)) {
    return fail("min_reference: must be in (0, reference_window] s", min_reference);
  }
  if (!(release_threshold > 0.0) || !std::isfinite(release_threshold)) {
    return fail("release_threshold: must be > 0 and finite", release_threshold);
  }
  if (!(level_time > 0.0) || !std::isfinite(level_time)) return fail("level_time: must be > 0 s and finite", level_time);
  if (!(max_event_duration > 0.0)) return fail("max_event_duration: must be > 0 s", max_event_duration);
  if (inputs < 0) return fail("inputs: must be >= 0", inputs);
  return true;
}

ContactDetector::ContactDetector(int nq, const DetectorOptions& options)
    : nq_(nq), options_(options), llt_(nq), white_(nq), tau_last_(nq), tau_min_(nq),
      run_tau_before_(Eigen::VectorXd::Zero(nq)) {
  CHECK_GE(nq, 1);
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("", 0, "detector options", error);
  // The load ring: two windows (the end test's and the held load's before it) or a window
  // and the baseline's guard, and the block being filled.
  win_blocks_ = options_.load_window_blocks;
  guard_blocks_ = static_cast<int>(
      std::ceil(options_.baseline_guard / options_.load_window * win_blocks_ - 1e-9));
  ring_ = win_blocks_ + std::max(guard_blocks_, win_blocks_) + 1;
  blk_sum_.setZero(nq_, ring_);
  for (Eigen::VectorXd* v : {&blk_t0_, &blk_dur_, &blk_g_}) v->setZero(ring_);
  // Sized by factorising the identity (not by move-assigning LLT(nq), whose uninitialised
  // info field UBSan reports as an invalid enum load).
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(nq_, nq_);
  noise_llt_.compute(identity);
  gate_llt_.compute(identity);
  gate_cov_.setZero(nq_, nq_);
  for (Eigen::VectorXd* v : {&base_, &rest_ref_, &load_, &load_held_, &diff_, &white_noise_}) {
    v->setZero(nq_);
  }
  d2_on_ = ChiSquareQuantile(1.0 - options_.false_alarm_rate, nq_);
  d2_off_ = ChiSquareQuantile(1.0 - options_.release_rate, nq_);
  d2_end_ = ChiSquareQuantile(1.0 - options_.load_end_level, nq_);
  // The candidate's buffers, reused by every candidate (Update allocates only to declare).
  candidate_.peak_tau.setZero(nq_);
  candidate_.peak_q.setZero(nq_);
  candidate_.tau_before.setZero(nq_);
  candidate_.peak_cov.setZero(nq_, nq_);
  if (options_.method == DetectionMethod::kChange) change_ = std::make_unique<ChangeTest>(nq_, options_);
  Reset();
}

ContactDetector::~ContactDetector() = default;
ContactDetector::ContactDetector(ContactDetector&&) noexcept = default;
ContactDetector& ContactDetector::operator=(ContactDetector&&) noexcept = default;

const std::vector<ContactEvent>& ContactDetector::events() const {
  return change_ ? change_->events() : events_;
}

double ContactDetector::change_threshold() const { return change_ ? change_->threshold() : 0.0; }

void ContactDetector::Reset() {
  events_.clear();
  started_ = false;
  phase_ = Phase::kIdle;
  below_since_ = -1.0;
  tau_last_.setZero();
  decay_since_before_ = 1.0;
  blk_cur_ = blk_done_ = 0;
  block_closed_ = false;
  rest_ = candidate_from_rest_ = false;
  run_open_ = false;
  if (change_) change_->Reset();
}

// One Update's sample and what Update derived from it, for the phase steps below.
struct ContactDetector::Sample {
  double t;
  const Eigen::VectorXd& q;
  const Eigen::VectorXd& tau_hat;
  const Eigen::MatrixXd& cov;
  double step_decay;  // exp(-int gamma) over the last step (trapezoid)
  const Eigen::MatrixXd* noise_cov;
  bool above_off;
  DetectorSample* out;
};

DetectorSample ContactDetector::Update(double t, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& tau_hat,
                                       const Eigen::MatrixXd& cov, double gamma) {
  return Update(t, q, tau_hat, cov, cov, gamma);
}

DetectorSample ContactDetector::Update(double t, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& tau_hat,
                                       const Eigen::MatrixXd& cov,
                                       const Eigen::MatrixXd& noise_cov, double gamma) {
  CHECK_EQ(options_.inputs, 0) << "detector: options.inputs > 0 needs the Update with u";
  return Update(t, q, no_input_, tau_hat, cov, noise_cov, gamma);
}

DetectorSample ContactDetector::Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                       const Eigen::VectorXd& tau_hat,
                                       const Eigen::MatrixXd& cov,
                                       const Eigen::MatrixXd& noise_cov, double gamma) {
  CHECK_EQ(u.size(), options_.inputs) << "u: expected " << options_.inputs;
  CHECK_EQ(q.size(), nq_) << "q: expected " << nq_ << ", got " << q.size();
  CHECK_EQ(tau_hat.size(), nq_) << "tau_hat: expected " << nq_ << ", got " << tau_hat.size();
  CHECK(cov.rows() == nq_ && cov.cols() == nq_)
      << "cov: expected " << nq_ << "x" << nq_ << ", got " << cov.rows() << "x" << cov.cols();
  CHECK(noise_cov.rows() == nq_ && noise_cov.cols() == nq_)
      << "noise_cov: expected " << nq_ << "x" << nq_ << ", got " << noise_cov.rows() << "x"
      << noise_cov.cols();
  CHECK(!started_ || t > t_last_) << "detector: time must increase (" << t << " after "
                                  << t_last_ << ")";
  CHECK(gamma > 0.0 && std::isfinite(gamma)) << "detector: gamma must be positive, got " << gamma;
  llt_.compute(cov);
  CHECK(llt_.info() == Eigen::Success) << "detector: covariance not positive definite";
  noise_ = &llt_;
  if (options_.end_by_load && &noise_cov != &cov) {
    noise_llt_.compute(noise_cov);
    CHECK(noise_llt_.info() == Eigen::Success) << "detector: noise_cov not positive definite";
    noise_ = &noise_llt_;
  }
  gamma_now_ = gamma;
  // d2 = tau^T Sigma^-1 tau = ||L^-1 tau||^2
  white_ = llt_.matrixL().solve(tau_hat);
  DetectorSample out;
  out.statistic = white_.squaredNorm();
  out.above_on = out.statistic > d2_on_;
  if (change_) {
    change_->Step(t, q, u, tau_hat, cov, noise_cov, gamma, out.statistic, &out);
    started_ = true;
    t_last_ = t;
    return out;
  }
  const double step_decay = started_ ? std::exp(-0.5 * (gamma + gamma_last_) * (t - t_last_)) : 1.0;
  if (options_.end_by_load) AdvanceLoad(t, tau_hat, gamma, step_decay);
  const Sample s{t, q, tau_hat, cov, step_decay, &noise_cov, out.statistic > d2_off_, &out};
  TrackRunAboveOn(s);
  switch (phase_) {
    case Phase::kIdle: StepIdle(s); break;
    case Phase::kCandidate: StepCandidate(s); break;
    case Phase::kContact: StepContact(s); break;
  }
  out.in_contact = phase_ == Phase::kContact;
  if (phase_ == Phase::kContact && !events_.empty()) events_.back().t_end = t;
  started_ = true;
  t_last_ = t;
  gamma_last_ = gamma;
  tau_last_ = tau_hat;
  return out;
}

// The load estimate l = (tau_hat - a tau_last) / (1 - a) of the last step (a = step_decay)
// into the block being filled; the block closes once it is Tw / blocks long at the
// current gain (then block_closed_ for this sample) and the next one starts here.
void ContactDetector::AdvanceLoad(double t, const Eigen::VectorXd& tau_hat, double gamma,
                                  double step_decay) {
  block_closed_ = false;
  if (!started_) {
    blk_cur_ = blk_done_ = 0;
  } else {
    // 1 - a from the exponent (accurate for small gamma h; h / (1 - a) -> 1 / gamma).
    const double h = t - t_last_, gamma_mid = 0.5 * (gamma + gamma_last_);
    const double one_minus_a = std::max(-std::expm1(-gamma_mid * h), 1e-300);
    const int c = blk_cur_;
    blk_sum_.col(c) += (h / one_minus_a) * (tau_hat - step_decay * tau_last_);
    blk_g_[c] += h * h * (1.0 + step_decay) / one_minus_a * gamma_mid;
    blk_dur_[c] += h;
    if (blk_dur_[c] < options_.load_window / (gamma * win_blocks_) - 1e-12) return;
    block_closed_ = true;
    blk_done_ = std::min(blk_done_ + 1, ring_ - 1);
    blk_cur_ = (blk_cur_ + 1) % ring_;
  }
  const int c = blk_cur_;
  blk_sum_.col(c).setZero();
  blk_t0_[c] = t;
  blk_dur_[c] = blk_g_[c] = 0.0;
}

// The mean load over up to max_blocks completed blocks, the newest `skip` completed ones
// left out, none starting before t_from. Returns the number of blocks used (0: mean and
// the rest untouched); w: the mean's covariance is w W / 2; t0 the first block's start,
// oldest its index.
int ContactDetector::WindowLoad(int skip, int max_blocks, double t_from, Eigen::VectorXd* mean,
                                double* w, double* t0, int* oldest) const {
  double T = 0.0, g = 0.0;
  int n = 0;
  for (int j = 1 + skip; j <= blk_done_ && n < max_blocks; ++j) {
    const int i = (blk_cur_ - j + ring_) % ring_;
    if (blk_t0_[i] < t_from - 1e-12) break;
    if (n == 0) mean->setZero();
    *mean += blk_sum_.col(i);
    T += blk_dur_[i];
    g += blk_g_[i];
    *t0 = blk_t0_[i];
    *oldest = i;
    ++n;
  }
  if (n == 0) return 0;
  *mean /= T;
  *w = g / (T * T);
  return n;
}

// v^T (scale x noise_cov)^-1 v.
double ContactDetector::NoiseD2(const Eigen::VectorXd& v, double scale) {
  white_noise_ = noise_->matrixL().solve(v);
  return white_noise_.squaredNorm() / scale;
}

// The candidate's load baseline (see the header): the window ending baseline_guard before
// the candidate, after the previous event; without one, tau_hat before (cov gamma W / 2).
void ContactDetector::SetBaseline() {
  if (!options_.end_by_load) return;
  const double t_from = events_.empty() ? -std::numeric_limits<double>::infinity()
                                        : events_.back().t_end;
  double t0;
  int oldest;
  if (WindowLoad(guard_blocks_, win_blocks_, t_from, &base_, &base_w_, &t0, &oldest) > 0) return;
  base_ = candidate_.tau_before;
  base_w_ = started_ ? gamma_last_ : gamma_now_;
}

// At a completed block in an open event: is the load over the last Tw (starting at or
// after the event's start and peak) back at the baseline? Then the event ends at the
// release estimated inside the window and the detector rests on that level (header).
bool ContactDetector::TryEndByLoad(const Sample& s) {
  if (!options_.end_by_load || !block_closed_) return false;
  ContactEvent& e = events_.back();
  double w, t0;
  int oldest;
  if (WindowLoad(0, win_blocks_, e.t_start, &load_, &w, &t0, &oldest) < win_blocks_) return false;
  if (t0 < e.t_peak - 1e-12) return false;
  diff_ = load_ - base_;
  if (!(NoiseD2(diff_, (w + base_w_) / gamma_now_) < d2_end_)) return false;
  e.t_end = t0 + ReleaseFraction(e.t_start, w) * (s.t - t0);
  e.open = false;
  e.end_reason = EventEnd::kLoad;
  s.out->event_ended = true;
  phase_ = Phase::kIdle;
  below_since_ = -1.0;
  rest_ = true;
  rest_ref_ = load_;
  rest_w_ = w;
  rest_from_ = e.t_end;
  UpdateRestGate(s.cov, *s.noise_cov);
  return true;
}

// Where in the end window (its mean load_ - base_ in diff_, weight w) the load was
// released, as a fraction of the window: the projection on l_held - base_, l_held the
// mean load of the completed blocks before the window (up to win_blocks_, from t_start);
// 0 without them or when l_held - base_ is within the window's noise (d2 < d2_end_).
double ContactDetector::ReleaseFraction(double t_start, double w) {
  double w_held, t0;
  int oldest;
  if (WindowLoad(win_blocks_, win_blocks_, t_start, &load_held_, &w_held, &t0, &oldest) == 0) {
    return 0.0;
  }
  load_held_ -= base_;
  if (!(NoiseD2(load_held_, (w + w_held) / gamma_now_) > d2_end_)) return 0.0;
  // phi = <diff, d> / <d, d> in the noise metric (S^-1).
  noise_->matrixL().solveInPlace(load_held_);
  noise_->matrixL().solveInPlace(diff_);
  return std::clamp(diff_.dot(load_held_) / load_held_.squaredNorm(), 0.0, 1.0);
}

// At rest: has the load over the last Tw / 4 of completed blocks after t_end moved away
// from the rest level? d2 > d2_on under the noise of both means plus 2 (Sigma - noise
// cov), a change of posture's bias (see the header). Once per block (and at rest start).
void ContactDetector::UpdateRestGate(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& noise_cov) {
  double w, t0;
  int oldest;
  const int n = WindowLoad(0, std::max(1, win_blocks_ / 4), rest_from_, &load_, &w, &t0, &oldest);
  if (n == 0) {
    rest_changed_ = false;
    return;
  }
  diff_ = load_ - rest_ref_;
  gate_cov_ = 2.0 * cov;
  gate_cov_ += ((w + rest_w_) / gamma_now_ - 2.0) * noise_cov;
  gate_llt_.compute(gate_cov_);
  // Not positive definite only if noise_cov > cov in some direction (inconsistent input):
  // then the noise alone.
  if (gate_llt_.info() != Eigen::Success) {
    rest_changed_ = NoiseD2(diff_, (w + rest_w_) / gamma_now_) > d2_on_;
    return;
  }
  white_noise_ = gate_llt_.matrixL().solve(diff_);
  rest_changed_ = white_noise_.squaredNorm() > d2_on_;
}

void ContactDetector::UpdatePeak(const Sample& s, ContactEvent* e) const {
  const double n = s.tau_hat.norm();
  e->max_tau_norm = std::max(e->max_tau_norm, n);
  if (s.out->statistic > e->peak_statistic) {
    e->peak_statistic = s.out->statistic;
    e->t_peak = e->t_hold_end = s.t;
    e->peak_tau = s.tau_hat;
    e->peak_cov = s.cov;
    e->peak_q = s.q;
    e->peak_tau_norm = n;
    e->decay_to_peak = decay_since_before_;
  }
}

// The candidate becomes a contact event at this sample.
void ContactDetector::DeclareCandidate(const Sample& s) {
  candidate_.t_detect = s.t;
  events_.push_back(candidate_);
  s.out->event_declared = true;
  phase_ = Phase::kContact;
  below_since_ = -1.0;
  split_since_ = -1.0;
  rest_ = candidate_from_rest_ = false;
  ResetMinimum(s.t, s.tau_hat, s.out->statistic);
}

// The last sample before the current run of samples above ON, and the decay since: the
// baseline of a candidate the rest gate lets start later in the run (the candidate would
// otherwise take its baseline from a sample the new load already moved: on the PCC twin's
// pole pushes that shrank the localised force by 8 %).
void ContactDetector::TrackRunAboveOn(const Sample& s) {
  if (!s.out->above_on) {
    run_open_ = false;
    return;
  }
  if (run_open_) {
    run_decay_ *= s.step_decay;
    return;
  }
  run_open_ = true;
  run_t_before_ = started_ ? t_last_ : s.t;
  if (started_) {
    run_tau_before_ = tau_last_;
  } else {
    run_tau_before_.setZero(nq_);
  }
  run_decay_ = s.step_decay;
}

void ContactDetector::StepIdle(const Sample& s) {
  if (rest_) {
    if (block_closed_) UpdateRestGate(s.cov, *s.noise_cov);
    // Back near zero as long as the OFF test would have ended the event: the zero test
    // alone again (so no excursion the old logic merged into one event becomes two).
    if (s.above_off) {
      below_since_ = -1.0;
    } else if (below_since_ < 0) {
      below_since_ = s.t;
    }
    if (below_since_ >= 0 && s.t - below_since_ >= options_.min_off_duration - 1e-9) {
      rest_ = false;
    }
  }
  if (!s.out->above_on) return;
  // At rest, the decay toward the level and the level itself are no new load.
  if (rest_ && !rest_changed_) return;
  candidate_from_rest_ = rest_;
  gate_confirmed_ = false;
  // A fresh candidate, keeping its vectors' buffers (allocation-free after the first):
  // every vector is assigned below or by UpdatePeak before it is read.
  Eigen::VectorXd peak_tau = std::move(candidate_.peak_tau), peak_q = std::move(candidate_.peak_q);
  Eigen::VectorXd tau_before = std::move(candidate_.tau_before);
  Eigen::MatrixXd peak_cov = std::move(candidate_.peak_cov);
  candidate_ = ContactEvent();
  candidate_.peak_tau = std::move(peak_tau);
  candidate_.peak_q = std::move(peak_q);
  candidate_.tau_before = std::move(tau_before);
  candidate_.peak_cov = std::move(peak_cov);
  candidate_.t_start = s.t;
  if (candidate_from_rest_ && run_open_) {  // started late in the run by the rest gate
    candidate_.t_before = run_t_before_;
    candidate_.tau_before = run_tau_before_;
    decay_since_before_ = run_decay_;
  } else {
    candidate_.t_before = started_ ? t_last_ : s.t;
    if (started_) {
      candidate_.tau_before = tau_last_;
    } else {
      candidate_.tau_before.setZero(nq_);
    }
    decay_since_before_ = s.step_decay;
  }
  SetBaseline();
  UpdatePeak(s, &candidate_);
  phase_ = Phase::kCandidate;
  if (options_.min_duration <= 0.0) DeclareCandidate(s);
}

void ContactDetector::StepCandidate(const Sample& s) {
  decay_since_before_ *= s.step_decay;
  bool holds = s.above_off;
  // From rest: and the load stays away from the rest level, confirmed by a later block.
  bool confirmed = true;
  if (candidate_from_rest_) {
    if (block_closed_) {
      UpdateRestGate(s.cov, *s.noise_cov);
      gate_confirmed_ = gate_confirmed_ || rest_changed_;
    }
    holds = holds && rest_changed_;
    confirmed = gate_confirmed_;
  }
  if (!holds) {
    phase_ = Phase::kIdle;
    return;
  }
  UpdatePeak(s, &candidate_);
  if (confirmed && s.t - candidate_.t_start >= options_.min_duration - 1e-9) DeclareCandidate(s);
}

// A new contact inside an open event (see the header): the part of tau_hat that free decay
// from the least-loaded sample since the peak does not explain. Armed only once d2 has
// fallen below split_drop of the peak (the load was released), so that a held contact is
// not split. Returns true when the open event ended and a new one started at this sample.
bool ContactDetector::TrySplit(const Sample& s) {
  const bool armed = options_.split_drop > 0.0 &&
                     d2_min_ < options_.split_drop * events_.back().peak_statistic;
  if (armed) {
    diff_ = s.tau_hat - decay_since_min_ * tau_min_;
    white_ = llt_.matrixL().solve(diff_);
  }
  if (!armed || !(white_.squaredNorm() > d2_on_)) {
    split_since_ = -1.0;
    return false;
  }
  if (split_since_ < 0) split_since_ = s.t;
  if (s.t - split_since_ < options_.min_duration - 1e-9) return false;
  ContactEvent& old = events_.back();
  old.t_end = t_min_;
  old.open = false;
  old.end_reason = EventEnd::kSplit;
  s.out->event_ended = true;
  ContactEvent e;
  e.t_start = split_since_;
  e.t_detect = s.t;
  e.t_before = t_min_;
  e.tau_before = tau_min_;
  decay_since_before_ = decay_since_min_;
  UpdatePeak(s, &e);
  events_.push_back(e);
  s.out->event_declared = true;
  below_since_ = -1.0;
  split_since_ = -1.0;
  ResetMinimum(s.t, s.tau_hat, s.out->statistic);
  return true;
}

void ContactDetector::StepContact(const Sample& s) {
  decay_since_before_ *= s.step_decay;
  decay_since_min_ *= s.step_decay;
  if (TrySplit(s)) return;
  if (split_since_ < 0 && TryEndByLoad(s)) return;
  ContactEvent& e = events_.back();
  if (s.above_off) {
    below_since_ = -1.0;
    // While a split is pending the samples belong to the new contact: were they this
    // event's peak, the split would end it (at t_min_) before its own peak.
    if (split_since_ < 0) {
      const bool new_peak = s.out->statistic > e.peak_statistic;
      UpdatePeak(s, &e);
      if (new_peak) ResetMinimum(s.t, s.tau_hat, s.out->statistic);
    }
  } else {
    if (below_since_ < 0) below_since_ = s.t;
    if (s.t - below_since_ >= options_.min_off_duration - 1e-9) {
      e.t_end = below_since_;
      e.open = false;
      e.end_reason = EventEnd::kBelowOff;
      s.out->event_ended = true;
      phase_ = Phase::kIdle;
    }
  }
  if (s.out->statistic < d2_min_ && split_since_ < 0) {
    ResetMinimum(s.t, s.tau_hat, s.out->statistic);
  }
}

void ContactDetector::ResetMinimum(double t, const Eigen::VectorXd& tau_hat, double d2) {
  t_min_ = t;
  tau_min_ = tau_hat;
  d2_min_ = d2;
  decay_since_min_ = 1.0;
}

void ContactDetector::Finish() {
  if (change_) change_->Finish();
  if (phase_ == Phase::kContact && !events_.empty()) {
    events_.back().t_end = below_since_ >= 0 ? below_since_ : t_last_;
    events_.back().open = false;
    events_.back().end_reason = EventEnd::kLogEnd;
  }
  phase_ = Phase::kIdle;
}

}  // namespace softdob
