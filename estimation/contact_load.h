#ifndef SOFTDOB_ESTIMATION_CONTACT_LOAD_H_
#define SOFTDOB_ESTIMATION_CONTACT_LOAD_H_

// The settled load of a contact against its pre-contact baseline (docs/contact.md).
//
// The observer's output lags the load: Theorem 1, tau_hat' = gamma (tau_ext + b - tau_hat)
// (b the model's bias at the posture), so within a 2 s push at gamma = 0.5 tau_hat reaches
// ~0.6 of the load. Inverted per sample (exact for a load held over the step, a = exp(-gamma h)),
//     l_k = (tau_hat_k - a tau_hat_{k-1}) / (1 - a)
// follows tau_ext + b without lag, with white noise of covariance (1 + a) / (1 - a) gamma W / 2
// on Theorem 3's noise (intensity W). The tracker keeps l, q and that weight for the last
// `capacity` samples (a ring allocated once) and gives, for an event that started at t_start
// and whose statistic peaked at t_peak (so far, for an open event):
//  - the PLATEAU: the mean of l over [t_start + settle_fraction D, t_start + release_fraction D],
//    D = t_peak - t_start. The observer's output rises while a load is held, so it peaks at
//    the release (or within the hold once it has converged): the window lies in the held
//    part whatever the event's end, which may come seconds after the release at a small
//    gamma. The arm settles under the push after its onset (settle_fraction);
//  - the BASELINE: the mean of l over baseline_window / gamma ending baseline_guard / gamma
//    before t_start (the contact-free level, which carries the posture's bias b), from no
//    earlier than `not_before` (the previous event's end), or, when that leaves no sample
//    (at a small gamma an event ends seconds after its release, and the next contact may
//    start before), from no earlier than `previous_peak` (the previous event's peak, its
//    release) + baseline_guard / gamma;
//  - the contact load tau = plateau - baseline, its noise covariance
//    W (sum_plateau g_k / n_p^2 + sum_baseline g_k / n_b^2), g_k = (1 + a_k) / (1 - a_k) gamma_k / 2,
//    and the mean posture q over the plateau (where the load is localised).
// Online, for an event still open, the same with its peak so far (a provisional value).
// Push is allocation-free; CHECKs sizes.

#include <Eigen/Core>
#include <limits>
#include <string>

namespace softdob {

struct ContactLoadOptions {
  int capacity = 8192;            // samples of history (>= 16)
  double settle_fraction = 0.5;   // in [0, release_fraction)
  double release_fraction = 0.9;  // in (settle_fraction, 1]
  double baseline_window = 2.0;   // > 0, x 1/gamma (DetectorOptions::load_window's unit)
  double baseline_guard = 0.5;    // >= 0, x 1/gamma
  double refine_interval = 0.5;   // [s] > 0: online refinement period of an open event
  bool IsValid(std::string* error) const;
};

struct ContactLoad {
  bool valid = false;           // the plateau holds at least one sample
  double t_from = 0, t_to = 0;  // [s] the plateau window
  double base_from = 0, base_to = 0;  // [s] the baseline window (empty: no baseline)
  int samples = 0, base_samples = 0;
  bool has_baseline = false;    // false: no sample before the event (baseline 0)
  Eigen::VectorXd tau;          // nq [N]: plateau - baseline
  Eigen::MatrixXd noise_cov;    // nq x nq [N^2]
  Eigen::VectorXd q;            // nq: the mean posture over the plateau
};

class ContactLoadTracker {
 public:
  ContactLoadTracker(int nq, const ContactLoadOptions& options);
  void Reset();
  // One accepted sample: t [s] increasing (CHECKed), q (nq), tau_hat (nq) [N], gamma [1/s] > 0.
  void Push(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat, double gamma);
  // The contact load of the event that started at t_start and peaked at t_peak (see the
  // header); noise_intensity W (nq x nq) [N^2 s]. Samples that fell out of the ring are not used.
  // previous_peak: NaN (the default) for no fallback.
  ContactLoad Load(double t_start, double t_peak, double not_before,
                   const Eigen::MatrixXd& noise_intensity,
                   double previous_peak = std::numeric_limits<double>::quiet_NaN()) const;
  const ContactLoadOptions& options() const { return options_; }

 private:
  // Sums over the kept samples with t in [t0, t1]: l, q, g; returns the count.
  int Sum(double t0, double t1, Eigen::VectorXd* l, Eigen::VectorXd* q, double* g) const;
  int nq_;
  ContactLoadOptions options_;
  Eigen::MatrixXd l_, q_;
  Eigen::VectorXd t_, g_, gamma_;
  Eigen::VectorXd tau_last_;
  double t_last_ = 0.0;
  long long count_ = 0;  // samples pushed since Reset
};

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_CONTACT_LOAD_H_
