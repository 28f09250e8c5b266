#include "estimation/contact_detector.h"

#include <glog/logging.h>

#include <cmath>
#include <limits>

#include "problems/errors.h"

namespace softdob {
namespace {

// Regularised lower incomplete gamma P(a, x), a > 0, x >= 0 (Numerical Recipes 6.2).
double RegularisedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
  constexpr double kEps = 1e-16;
  constexpr int kMaxIter = 100000;
  if (x < a + 1.0) {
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
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double ChiSquareCdf(double x, int dof) {
  CHECK_GE(dof, 1) << "chi-square dof";
  if (!(x > 0.0)) return 0.0;
  if (std::isinf(x)) return 1.0;
  return RegularisedGammaP(0.5 * dof, 0.5 * x);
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
  return true;
}

ContactDetector::ContactDetector(int nq, const DetectorOptions& options)
    : nq_(nq), options_(options), llt_(nq), white_(nq), tau_last_(nq), tau_min_(nq) {
  CHECK_GE(nq, 1);
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("", 0, "detector options", error);
  d2_on_ = ChiSquareQuantile(1.0 - options_.false_alarm_rate, nq_);
  d2_off_ = ChiSquareQuantile(1.0 - options_.release_rate, nq_);
  // The candidate's buffers, reused by every candidate (Update allocates only to declare).
  candidate_.peak_tau.setZero(nq_);
  candidate_.peak_q.setZero(nq_);
  candidate_.tau_before.setZero(nq_);
  candidate_.peak_cov.setZero(nq_, nq_);
  Reset();
}

void ContactDetector::Reset() {
  events_.clear();
  started_ = false;
  phase_ = Phase::kIdle;
  below_since_ = -1.0;
  tau_last_.setZero();
  decay_since_before_ = 1.0;
}

// One Update's sample and what Update derived from it, for the phase steps below.
struct ContactDetector::Sample {
  double t;
  const Eigen::VectorXd& q;
  const Eigen::VectorXd& tau_hat;
  const Eigen::MatrixXd& cov;
  double step_decay;  // exp(-int gamma) over the last step (trapezoid)
  bool above_off;
  DetectorSample* out;
};

DetectorSample ContactDetector::Update(double t, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& tau_hat,
                                       const Eigen::MatrixXd& cov, double gamma) {
  CHECK_EQ(q.size(), nq_) << "q: expected " << nq_ << ", got " << q.size();
  CHECK_EQ(tau_hat.size(), nq_) << "tau_hat: expected " << nq_ << ", got " << tau_hat.size();
  CHECK(cov.rows() == nq_ && cov.cols() == nq_)
      << "cov: expected " << nq_ << "x" << nq_ << ", got " << cov.rows() << "x" << cov.cols();
  CHECK(!started_ || t > t_last_) << "detector: time must increase (" << t << " after "
                                  << t_last_ << ")";
  llt_.compute(cov);
  CHECK(llt_.info() == Eigen::Success) << "detector: covariance not positive definite";
  // d2 = tau^T Sigma^-1 tau = ||L^-1 tau||^2
  white_ = llt_.matrixL().solve(tau_hat);
  DetectorSample out;
  out.statistic = white_.squaredNorm();
  out.above_on = out.statistic > d2_on_;
  const Sample s{t,
                 q,
                 tau_hat,
                 cov,
                 started_ ? std::exp(-0.5 * (gamma + gamma_last_) * (t - t_last_)) : 1.0,
                 out.statistic > d2_off_,
                 &out};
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

void ContactDetector::UpdatePeak(const Sample& s, ContactEvent* e) const {
  const double n = s.tau_hat.norm();
  e->max_tau_norm = std::max(e->max_tau_norm, n);
  if (s.out->statistic > e->peak_statistic) {
    e->peak_statistic = s.out->statistic;
    e->t_peak = s.t;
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
  ResetMinimum(s.t, s.tau_hat, s.out->statistic);
}

void ContactDetector::StepIdle(const Sample& s) {
  if (!s.out->above_on) return;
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
  candidate_.t_before = started_ ? t_last_ : s.t;
  if (started_) {
    candidate_.tau_before = tau_last_;
  } else {
    candidate_.tau_before.setZero(nq_);
  }
  decay_since_before_ = s.step_decay;
  UpdatePeak(s, &candidate_);
  phase_ = Phase::kCandidate;
  if (options_.min_duration <= 0.0) DeclareCandidate(s);
}

void ContactDetector::StepCandidate(const Sample& s) {
  decay_since_before_ *= s.step_decay;
  if (!s.above_off) {
    phase_ = Phase::kIdle;
    return;
  }
  UpdatePeak(s, &candidate_);
  if (s.t - candidate_.t_start >= options_.min_duration - 1e-9) DeclareCandidate(s);
}

// A new contact inside an open event (see the header): the part of tau_hat that free decay
// from the least-loaded sample since the peak does not explain. Armed only once d2 has
// fallen below split_drop of the peak (the load was released), so that a held contact is
// not split. Returns true when the open event ended and a new one started at this sample.
bool ContactDetector::TrySplit(const Sample& s) {
  const bool armed = options_.split_drop > 0.0 &&
                     d2_min_ < options_.split_drop * events_.back().peak_statistic;
  if (armed) white_ = llt_.matrixL().solve(s.tau_hat - decay_since_min_ * tau_min_);
  if (!armed || !(white_.squaredNorm() > d2_on_)) {
    split_since_ = -1.0;
    return false;
  }
  if (split_since_ < 0) split_since_ = s.t;
  if (s.t - split_since_ < options_.min_duration - 1e-9) return false;
  ContactEvent& old = events_.back();
  old.t_end = t_min_;
  old.open = false;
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
  if (phase_ == Phase::kContact && !events_.empty()) {
    events_.back().t_end = below_since_ >= 0 ? below_since_ : t_last_;
    events_.back().open = false;
  }
  phase_ = Phase::kIdle;
}

}  // namespace softdob
