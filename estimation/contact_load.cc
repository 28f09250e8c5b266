#include "estimation/contact_load.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace softdob {

bool ContactLoadOptions::IsValid(std::string* error) const {
  if (capacity < 16) {
    *error = "capacity: must be >= 16";
    return false;
  }
  if (!(settle_fraction >= 0.0 && settle_fraction < release_fraction && release_fraction <= 1.0)) {
    *error = "settle_fraction, release_fraction: need 0 <= settle < release <= 1";
    return false;
  }
  if (!(baseline_window > 0.0) || !std::isfinite(baseline_window)) {
    *error = "baseline_window: must be finite and > 0";
    return false;
  }
  if (!(baseline_guard >= 0.0) || !std::isfinite(baseline_guard)) {
    *error = "baseline_guard: must be finite and >= 0";
    return false;
  }
  if (!(refine_interval > 0.0) || !std::isfinite(refine_interval)) {
    *error = "refine_interval: must be finite and > 0";
    return false;
  }
  return true;
}

ContactLoadTracker::ContactLoadTracker(int nq, const ContactLoadOptions& options)
    : nq_(nq), options_(options) {
  CHECK_GE(nq, 1);
  std::string e;
  CHECK(options_.IsValid(&e)) << "contact load options: " << e;
  l_.setZero(nq, options_.capacity);
  q_.setZero(nq, options_.capacity);
  t_.setZero(options_.capacity);
  g_.setZero(options_.capacity);
  gamma_.setZero(options_.capacity);
  tau_last_.setZero(nq);
}

void ContactLoadTracker::Reset() { count_ = 0; }

void ContactLoadTracker::Push(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat,
                              double gamma) {
  CHECK_EQ(q.size(), nq_);
  CHECK_EQ(tau_hat.size(), nq_);
  const int i = static_cast<int>(count_ % options_.capacity);
  if (count_ == 0) {
    l_.col(i) = tau_hat;  // no previous sample: the output itself
    g_[i] = 0.5 * gamma;
  } else {
    CHECK_GT(t, t_last_) << "contact load: time must increase";
    const double a = std::exp(-gamma * (t - t_last_));
    l_.col(i) = (tau_hat - a * tau_last_) / (1.0 - a);
    g_[i] = (1.0 + a) / (1.0 - a) * 0.5 * gamma;
  }
  q_.col(i) = q;
  t_[i] = t;
  gamma_[i] = gamma;
  tau_last_ = tau_hat;
  t_last_ = t;
  ++count_;
}

int ContactLoadTracker::Sum(double t0, double t1, Eigen::VectorXd* l, Eigen::VectorXd* q,
                            double* g) const {
  l->setZero(nq_);
  q->setZero(nq_);
  *g = 0.0;
  int n = 0;
  const long long kept = std::min<long long>(count_, options_.capacity);
  for (long long back = 0; back < kept; ++back) {
    const int i = static_cast<int>((count_ - 1 - back) % options_.capacity);
    if (t_[i] < t0) break;
    if (t_[i] > t1) continue;
    *l += l_.col(i);
    *q += q_.col(i);
    *g += g_[i];
    ++n;
  }
  return n;
}

ContactLoad ContactLoadTracker::Load(double t_start, double t_peak, double not_before,
                                     const Eigen::MatrixXd& noise_intensity,
                                     double previous_peak) const {
  CHECK(noise_intensity.rows() == nq_ && noise_intensity.cols() == nq_);
  ContactLoad out;
  out.tau.setZero(nq_);
  out.q.setZero(nq_);
  out.noise_cov.setZero(nq_, nq_);
  if (count_ == 0) return out;
  const double d = std::max(0.0, t_peak - t_start);
  out.t_from = t_start + options_.settle_fraction * d;
  out.t_to = t_start + options_.release_fraction * d;
  Eigen::VectorXd l, q;
  double g = 0.0;
  out.samples = Sum(out.t_from, out.t_to, &l, &q, &g);
  if (out.samples == 0) {  // a window shorter than a sample: the sample at t_to or before
    const long long kept = std::min<long long>(count_, options_.capacity);
    for (long long back = 0; back < kept; ++back) {
      const int i = static_cast<int>((count_ - 1 - back) % options_.capacity);
      if (t_[i] <= out.t_to) {
        l = l_.col(i);
        q = q_.col(i);
        g = g_[i];
        out.samples = 1;
        out.t_from = out.t_to = t_[i];
        break;
      }
    }
    if (out.samples == 0) return out;
  }
  out.valid = true;
  const double n = out.samples;
  out.tau = l / n;
  out.q = q / n;
  double weight = g / (n * n);
  // The baseline at the gain of the event's first kept sample at or after t_start.
  double gamma = 0.0;
  const long long kept = std::min<long long>(count_, options_.capacity);
  for (long long back = 0; back < kept; ++back) {
    const int i = static_cast<int>((count_ - 1 - back) % options_.capacity);
    if (t_[i] < t_start) break;
    gamma = gamma_[i];
  }
  if (gamma > 0.0) {
    out.base_to = t_start - options_.baseline_guard / gamma;
    const double earliest = out.base_to - options_.baseline_window / gamma;
    // After the previous event's end; when that leaves no sample, after its peak (its
    // release) plus the guard.
    for (const double from : {not_before, previous_peak + options_.baseline_guard / gamma}) {
      if (std::isnan(from)) continue;  // no fallback
      out.base_from = std::max(from, earliest);
      if (!(out.base_to > out.base_from)) continue;
      Eigen::VectorXd lb, qb;
      double gb = 0.0;
      out.base_samples = Sum(out.base_from, out.base_to, &lb, &qb, &gb);
      if (out.base_samples == 0) continue;
      const double nb = out.base_samples;
      out.tau -= lb / nb;
      weight += gb / (nb * nb);
      out.has_baseline = true;
      break;
    }
    if (!out.has_baseline) out.base_from = out.base_to;  // empty
  }
  out.noise_cov = weight * noise_intensity;
  return out;
}

}  // namespace softdob
