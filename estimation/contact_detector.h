#ifndef SOFTDOB_ESTIMATION_CONTACT_DETECTOR_H_
#define SOFTDOB_ESTIMATION_CONTACT_DETECTOR_H_

// Contact detection on the observer's output (issue 8). At each sample the test statistic
//     d2 = tau_hat^T Sigma^-1 tau_hat
// is formed, Sigma (nq x nq) the predicted covariance of tau_hat without contact
// (estimate_covariance.h: Theorem 3's gamma W / 2 + the GP's predictive variance + a
// model-error term, all estimated from contact-free data). If tau_hat ~ N(0, Sigma)
// without contact, d2 ~ chi-square(nq), so the ON threshold for a per-sample false-alarm
// probability alpha is the chi-square quantile
//     d2_on = ChiSquareQuantile(1 - alpha, nq).
//
// WHAT alpha MEANS (and what it does not). alpha is the probability that ONE contact-free
// sample exceeds d2_on: the marginal exceedance rate, "the fraction of contact-free samples
// flagged by the raw test". That is what the chi-square quantile gives, and it holds for a
// time-correlated signal too (correlation changes how exceedances cluster, not their
// marginal probability). It is NOT the rate of declared contacts: the observer's output is
// low-pass filtered (correlation time ~ 1/gamma, 2 s on the twin), so exceedances come in
// runs of many samples, and the minimum duration and the hysteresis below remove only the
// short runs. The rate of false contact EVENTS (per minute, or per decision window) then
// depends on the correlation structure and is not a function of alpha alone; it must be
// measured (benchmarks/reproduce/claims_detect.cc reports both).
//
// Event logic (hysteresis and minimum duration):
//  - a candidate starts at the first sample with d2 > d2_on; it becomes a contact event when
//    d2 has stayed above d2_off for min_duration seconds (t_detect, the online detection
//    time); a drop below d2_off before that discards the candidate;
//  - an event ends at the first sample after which d2 stays below d2_off for
//    min_off_duration seconds (t_end: the first of those samples);
//  - d2_off = ChiSquareQuantile(1 - release_rate, nq) <= d2_on (release_rate >= alpha).
//  - a NEW contact inside an open event (the observer's output decays with time constant
//    1/gamma after a release, 2 s on the twin, so a push a few seconds after another finds
//    the statistic still above OFF): with (t_m, tau_m) the sample of least d2 since the
//    event's last peak, Theorem 1 predicts tau_hat(t) = exp(-int_{t_m}^t gamma) tau_m
//    (+ the small bias) without a new load; when the unexplained part
//    tau_hat - exp(-int gamma) tau_m has d2 > d2_on for min_duration, the open event ends at
//    t_m and a new one starts (baseline tau_m at t_m). The test is armed only once d2 has
//    fallen below split_drop (0.25) of the event's peak, i.e. after a release: under a
//    HELD load tau_hat stays near its peak and free decay from any sample would not
//    explain it, which must not count as a new contact (free decay toward zero: toward
//    the noisy load baseline below, it split pure-noise events the old logic did not);
//  - with end_by_load (default), an event also ends when the LOAD ends (issue 18, below).
//
// ENDING AN EVENT WHEN THE CONTACT ENDS (issue 18). The OFF test above waits for tau_hat
// itself to come back near zero: after a release tau_hat decays with time constant 1/gamma
// (Theorem 1), so with gamma = 0.5 the event outlasted the release by > 5 s, and at a
// posture whose model bias b keeps tau_hat above OFF without contact the event never
// ended and swallowed the next contact. The load itself is not delayed: Theorem 1,
// tau_hat' = gamma (tau_ext + b - tau_hat), inverts to tau_ext + b = tau_hat + tau_hat' /
// gamma, per sample (exact for a load held over the step, a = exp(-gamma h))
//     l_k = (tau_hat_k - a tau_hat_{k-1}) / (1 - a),
// a fast but noisy load estimate: on the OU noise of Theorem 3 (intensity W, stationary
// covariance gamma W / 2) its mean over a window of length T has covariance ~W / T (the
// exact discrete sum is kept: sum h^2 (1 + a) / (1 - a) gamma / T^2 x W / 2), so over
// Tw = load_window / gamma (2 / gamma: 4 s at gamma = 0.5, 0.2 s at 10) it is as noisy
// as tau_hat itself (gamma W / 2) but responds within Tw instead of ~5 / gamma.
//  - The means of l over blocks of Tw / load_window_blocks are kept in a ring (fixed
//    size, allocated in the constructor; block lengths follow the current gamma);
//  - baseline: when a candidate starts, the mean load over the Tw before it, ending
//    baseline_guard / gamma before t_start (the load's onset precedes the first sample
//    above ON) and starting no earlier than the previous event's end: the pre-contact
//    level, which carries the posture's bias b (without history: tau_hat before);
//  - END: at each completed block while an event is open, the mean load over the last
//    Tw, if that window starts at or after the event's start and peak, is tested
//    against the baseline with the NOISE covariance only (the bias cancels in the
//    difference; Update's noise_cov, gamma W / 2 at the current gain):
//        d2_load = (l_Tw - l_base)^T (C_Tw + C_base)^-1 (l_Tw - l_base) < d2_end,
//    d2_end = ChiSquareQuantile(1 - load_end_level, nq) (a window entirely after the
//    release fails with probability load_end_level: the baseline's own error is common
//    to all of an event's windows, so a median threshold stalled for seconds). The
//    release is then inside this window or at its start: with l_held the mean load over
//    up to Tw of completed blocks before the window (after t_start), the window's mean is
//    l_base + phi (l_held - l_base) for a release at t0 + phi Tw, so
//        t_end = t0 + clamp(phi_hat, 0, 1) T,   phi_hat the projection of l_Tw - l_base
//    on l_held - l_base (t0 when l_held is not farther from the baseline than the
//    window's noise). The decision comes ~Tw after the release. A held load keeps l at
//    tau_ext + b, far from the baseline, so it does not end; the OFF test still ends an
//    event too (whichever comes first);
//  - REST: after an end by load tau_hat is still decaying toward the baseline (for
//    ~3 / gamma), and at a biased posture stays above OFF or ON. Until d2 has stayed
//    below OFF for min_off_duration (when the OFF test would have ended the event), a new
//    candidate then needs, besides d2 > d2_on, the mean load over the last Tw / 4 of
//    completed blocks after t_end to differ from the rest level l_ref (the end window's
//    load): d2 > d2_on under (w + w_ref) gamma W / 2 + 2 (Sigma - gamma W / 2), tested
//    at each block; and it must keep differing (with d2 > d2_off) for min_duration and
//    at the next block's test (a second, later window: noise rarely passes twice). The
//    second term is what a change of posture does to the level without contact (the
//    difference of two contact-free biases, each of covariance Sigma - gamma W / 2): a
//    new load at rest must be as significant against that as a contact is against zero.
//    So the decay and the bias start no event, a new load does (within a block or two),
//    and a mere change of posture at rest no more often than the old logic (which kept
//    the event open over it).
// The raw per-sample test (above_on, alpha) is unchanged; end_by_load = false restores
// the previous logic exactly.
// Each event records its start, detection and end times, the sample of largest d2 (its
// tau_hat, Sigma, q and ||tau_hat||), and the baseline: tau_hat at the last sample before
// the candidate started (for a candidate the rest gate let start later in a run above ON:
// the last sample before that run), with the observer's decay exp(-int gamma) since then, so that the
// contact's own part at the peak is tau_hat(t_peak) - exp(-int gamma) tau_hat(t_before)
// (Theorem 1: without contact tau_hat relaxes to the bias at rate gamma).
//
// Online use: construct, Update per sample: it allocates only at the sample that declares
// an event (the stored event's vectors and the events vector's growth; tested in
// tests/estimation/allocation_test.cc). CHECKs sizes; options throw InputError when invalid.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace softdob {

class ChangeTest;

// P(X <= x) for X ~ chi-square(dof): the regularised lower incomplete gamma P(dof/2, x/2)
// (series below a + 1, Lentz continued fraction above; relative accuracy ~1e-14).
// CHECKs dof >= 1; x <= 0 gives 0.
double ChiSquareCdf(double x, int dof);
// P(X >= x) = 1 - ChiSquareCdf(x, dof), from the upper incomplete gamma directly where that
// is the accurate side (x >= dof + 2), so small tails keep their relative accuracy instead
// of rounding to 0 (8.39e-16 at x = 80, dof = 5, where 1 - ChiSquareCdf is 0 or 1.1e-16). CHECKs dof >= 1; x <= 0 gives 1.
double ChiSquareSurvival(double x, int dof);
// The p-quantile (p in (0, 1), CHECKed): x with ChiSquareCdf(x, dof) = p, by bracketing
// and bisection to 1e-12 relative.
double ChiSquareQuantile(double p, int dof);
// The central (1 - level) band of the MEAN of n independent chi-square(dof) values:
// [Q(level/2, n dof) / n, Q(1 - level/2, n dof) / n] (level 0.05: the 95 % band).
void ChiSquareMeanBand(int dof, int n, double level, double* lo, double* hi);

// How an event ended.
enum class EventEnd { kOpen, kBelowOff, kLoad, kSplit, kLogEnd };

// Which test declares and ends events: the per-sample threshold test with hysteresis and
// the load-based end (this header), or the sequential change test on the load
// (change_test.h).
enum class DetectionMethod { kThreshold, kChange };

struct DetectorOptions {
  DetectionMethod method = DetectionMethod::kChange;
  // The change test (change_test.h). The rate of false events the user accepts on
  // contact-free motion [1/min] > 0; the onset threshold comes from it (calibrated: see
  // change_threshold).
  double false_event_rate = 1.0;
  double change_threshold = 0.0;   // > 0: the onset threshold on G itself (a calibration's)
  // > 0: the onset threshold in motion (u changed less than motion_settle ago; 0: the same
  // as at rest). The calibration gives each regime its own for the same rate.
  double change_threshold_motion = 0.0;
  double motion_settle = 2.5;      // [s] >= 0: after a change of u or a release, samples count as motion
  double block = 0.05;             // [s] > 0: the load's block
  double min_window = 0.2;         // [s] >= block: the shortest onset window
  double max_window = 3.2;         // [s] >= min_window: the longest onset window
  double reference_window = 2.0;   // [s] > 0
  double min_reference = 0.2;      // [s] in (0, reference_window]
  double release_threshold = 7.0;  // > 0: the CUSUM's release threshold
  double level_time = 1.0;         // [s] > 0: the contact level's exponential mean
  // [s] > 0: an event open this long is ended (a level that never returns to its baseline
  // is a bias the test mistook for a contact, e.g. one that began while the arm settled).
  double max_event_duration = 30.0;
  // Per coordinate, the variance of tau_hat's white (sample-to-sample) noise [N^2], which the
  // load's inversion amplifies by 1 / (1 - a)^2 (change_test.h); empty: none. From the
  // calibration (ChangeCalibration::white_noise).
  Eigen::VectorXd white_noise;
  // The load model (nq x 1, from the calibration: ChangeCalibration::load_model): the
  // variance a contact-free comparison of two windows at rest has beyond noise, per
  // coordinate (change_test.h); empty: 2 (Sigma - gamma W / 2).
  Eigen::MatrixXd load_model;
  // The inputs the change test reads (Update with u; 0: none, then |u_w - u_r| = 0). The
  // Estimator sets it to the model's nu.
  int inputs = 0;
  // The threshold test (method kThreshold) and the per-sample statistic of both methods.
  double false_alarm_rate = 0.01;  // alpha in (0, 0.5): per-sample exceedance probability
  double release_rate = 0.5;       // in [alpha, 1): d2_off quantile (0.5: the median)
  double min_duration = 0.2;       // [s] >= 0, above d2_off before an event is declared
  double min_off_duration = 0.5;   // [s] >= 0, below d2_off before an event ends
  // In [0, 1): the split test is armed once d2 has fallen below split_drop x the event's
  // peak (0: never split).
  double split_drop = 0.25;
  // Ending on the load (see the header). The times are in units of 1/gamma (the gain at
  // the sample), so they suit any gain.
  bool end_by_load = true;
  double load_window = 2.0;       // > 0 and finite: Tw = load_window / gamma [s]
  int load_window_blocks = 20;    // in [2, 1000]: t_end's resolution is Tw / blocks
  double baseline_guard = 0.5;    // >= 0 and finite: baseline ends this / gamma before t_start
  double load_end_level = 0.01;   // in (0, 0.5]: d2_end = ChiSquareQuantile(1 - this, nq)
  bool IsValid(std::string* error) const;
  bool ChangeOptionsValid(std::string* error) const;
};

struct ContactEvent {
  double t_start = 0.0;   // [s] first sample above d2_on
  double t_detect = 0.0;  // [s] declared (t_start + min_duration or later)
  // [s] kBelowOff: first sample of the final run below d2_off; kLoad: start of the first
  // load window back at the baseline; kSplit: the least-d2 sample before the new contact;
  // kLogEnd / open: the last sample (or the run below OFF in progress).
  double t_end = 0.0;
  bool open = true;       // not ended yet
  EventEnd end_reason = EventEnd::kOpen;
  double t_peak = 0.0;    // [s] sample of largest d2
  // [s] the end of the held load, where the contact load's plateau is measured up to
  // (contact_load.h): t_peak for the threshold test (the observer's output peaks at the
  // release), the release estimate t_end for the change test (the current sample while open).
  double t_hold_end = 0.0;
  double peak_statistic = 0.0;   // d2 at t_peak
  double peak_tau_norm = 0.0;    // ||tau_hat(t_peak)|| [N]
  Eigen::VectorXd peak_tau;      // nq, tau_hat(t_peak) [N]
  Eigen::MatrixXd peak_cov;      // nq x nq, Sigma(t_peak) [N^2]
  Eigen::VectorXd peak_q;        // nq, q(t_peak) [m]
  double max_tau_norm = 0.0;     // largest ||tau_hat|| over the event [N]
  // Baseline: tau_hat at the last sample before t_start, and exp(-int gamma) from there
  // to t_peak (1 for the first sample of a log).
  Eigen::VectorXd tau_before;    // nq [N]
  double t_before = 0.0;         // [s]
  double decay_to_peak = 1.0;
  // The contact's own part of tau_hat at the peak: peak_tau - decay_to_peak * tau_before.
  Eigen::VectorXd ContactTau() const { return peak_tau - decay_to_peak * tau_before; }
};

struct DetectorSample {
  double statistic = 0.0;   // d2
  bool above_on = false;    // d2 > d2_on (the raw per-sample test)
  bool in_contact = false;  // a declared event is open at this sample
  bool event_declared = false;  // an event was declared at this sample
  bool event_ended = false;     // an event ended (its t_end is at or before this sample)
  // The change test (method kChange): the onset GLR statistic G at the last closed block
  // (0 in contact) and the release CUSUM S (0 out of contact).
  double change_statistic = 0.0;
  double release_statistic = 0.0;
};

class ContactDetector {
 public:
  // nq >= 1 (CHECKed); throws InputError for invalid options.
  ContactDetector(int nq, const DetectorOptions& options = {});
  ~ContactDetector();
  ContactDetector(ContactDetector&&) noexcept;
  ContactDetector& operator=(ContactDetector&&) noexcept;

  // One sample: time t [s] (increasing, CHECKed), q (nq) [m], tau_hat (nq) [N], its
  // predicted covariance cov (nq x nq, symmetric positive definite; CHECKed by Cholesky)
  // [N^2], the observer's gain gamma [1/s] at this sample (for the baseline's decay).
  // The noise covariance is taken to be cov (use the overload below when it is known).
  DetectorSample Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat,
                        const Eigen::MatrixXd& cov, double gamma);
  // The same with noise_cov (nq x nq, positive definite, CHECKed) [N^2]: the noise-only
  // part of cov, Theorem 3's gamma W / 2 at this sample's gamma (no GP or model term),
  // used by the load tests (end, rest, see the header) where the bias cancels.
  DetectorSample Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat,
                        const Eigen::MatrixXd& cov, const Eigen::MatrixXd& noise_cov,
                        double gamma);
  // The same with the input u (options.inputs entries, CHECKed), which the change test's
  // load model reads: a change of u changes the model's bias without contact.
  DetectorSample Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                        const Eigen::VectorXd& tau_hat, const Eigen::MatrixXd& cov,
                        const Eigen::MatrixXd& noise_cov, double gamma);
  // Closes an open event at the last sample (end of a log).
  void Finish();
  void Reset();

  double on_threshold() const { return d2_on_; }
  // The change test's onset threshold on its statistic G (method kChange; 0 otherwise).
  double change_threshold() const;
  double load_end_threshold() const { return d2_end_; }
  double off_threshold() const { return d2_off_; }
  const DetectorOptions& options() const { return options_; }
  // Declared events, in order (the last one may be open).
  const std::vector<ContactEvent>& events() const;
  int nq() const { return nq_; }

 private:
  std::unique_ptr<ChangeTest> change_;  // method kChange
  Eigen::VectorXd no_input_;           // size 0
  int nq_;
  DetectorOptions options_;
  double d2_on_, d2_off_, d2_end_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd white_;
  std::vector<ContactEvent> events_;
  // State.
  bool started_ = false;
  double t_last_ = 0.0, gamma_last_ = 0.0;
  enum class Phase { kIdle, kCandidate, kContact } phase_ = Phase::kIdle;
  ContactEvent candidate_;
  double below_since_ = -1.0;      // in kContact: first sample of the current run below d2_off
  Eigen::VectorXd tau_last_;       // tau_hat at the previous sample
  double decay_since_before_ = 1.0;  // exp(-int gamma) from candidate_.t_before to now
  // In kContact: the sample of least d2 since the event's last peak, exp(-int gamma) since
  // then, and when the split test began to hold (-1: not).
  void ResetMinimum(double t, const Eigen::VectorXd& tau_hat, double d2);
  // The steps of Update, one per phase (contact_detector.cc).
  struct Sample;
  void UpdatePeak(const Sample& s, ContactEvent* e) const;
  void DeclareCandidate(const Sample& s);
  void StepIdle(const Sample& s);
  void StepCandidate(const Sample& s);
  void StepContact(const Sample& s);
  bool TrySplit(const Sample& s);
  double t_min_ = 0.0, d2_min_ = 0.0, decay_since_min_ = 1.0, split_since_ = -1.0;
  Eigen::VectorXd tau_min_;
  // The current run above ON (TrackRunAboveOn).
  void TrackRunAboveOn(const Sample& s);
  bool run_open_ = false;
  double run_t_before_ = 0.0, run_decay_ = 1.0;
  Eigen::VectorXd run_tau_before_;
  // Load estimate (end_by_load; see the header): a ring of blocks, each with the integral
  // of l dt, its length, its noise weight sum h^2 (1 + a) / (1 - a) gamma and its start
  // time. blk_cur_ is the block being filled.
  void AdvanceLoad(double t, const Eigen::VectorXd& tau_hat, double gamma, double step_decay);
  int WindowLoad(int skip, int max_blocks, double t_from, Eigen::VectorXd* mean, double* w,
                 double* t0, int* oldest) const;
  double NoiseD2(const Eigen::VectorXd& v, double scale);
  void SetBaseline();
  bool TryEndByLoad(const Sample& s);
  double ReleaseFraction(double t_start, double w);
  void UpdateRestGate(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& noise_cov);
  int win_blocks_ = 0, guard_blocks_ = 0, ring_ = 0, blk_cur_ = 0, blk_done_ = 0;
  bool block_closed_ = false;
  Eigen::MatrixXd blk_sum_;
  Eigen::VectorXd blk_t0_, blk_dur_, blk_g_;
  double gamma_now_ = 0.0;
  Eigen::LLT<Eigen::MatrixXd> noise_llt_;
  const Eigen::LLT<Eigen::MatrixXd>* noise_ = nullptr;  // noise_llt_ or llt_ (this sample)
  // The open event's load baseline and its covariance weight (cov = base_w_ W / 2).
  Eigen::VectorXd base_;
  double base_w_ = 0.0;
  // Rest after an end by load: the level (the end window's load) and its weight, from
  // when (t_end), and whether the recent load has left it (updated per block).
  bool rest_ = false, candidate_from_rest_ = false, rest_changed_ = false, gate_confirmed_ = false;
  Eigen::VectorXd rest_ref_;
  double rest_w_ = 0.0, rest_from_ = 0.0;
  Eigen::MatrixXd gate_cov_;
  Eigen::LLT<Eigen::MatrixXd> gate_llt_;
  Eigen::VectorXd load_, load_held_, diff_, white_noise_;  // scratch
};

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_CONTACT_DETECTOR_H_
