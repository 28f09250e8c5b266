#ifndef SOFTDOB_ESTIMATION_CHANGE_TEST_H_
#define SOFTDOB_ESTIMATION_CHANGE_TEST_H_

// Contact detection as a sequential test for abrupt changes in the mean of the load
// estimate (docs/detection.md): a generalised likelihood ratio (GLR) test for the onset and
// a CUSUM for the release, the tests for a change in a Gaussian mean of Basseville and
// Nikiforov's "Detection of Abrupt Changes" (1993), chapter 2 (the CUSUM, 2.2; the GLR for an
// unknown change magnitude, 2.4) and chapter 7 (vector observations).
//
// The load. Theorem 1 (tau_hat' = gamma (tau_ext + b - tau_hat)) inverted per sample,
//     l_k = (tau_hat_k - a tau_hat_{k-1}) / (1 - a),  a = exp(-gamma h),
// follows tau_ext + b without the observer's lag, with white noise of covariance
// c_k gamma W / 2, c_k = (1 + a) / (1 - a) (contact_load.h). Its means over blocks of
// `block` seconds are kept in a ring.
//
// Onset (GLR). At the end of every block, for each window of the last n blocks
// (n = min_window / block, twice that, ... up to max_window), the window's mean load m_w is compared with the mean
// m_r over the reference: up to reference_window s of blocks just before the window, after
// the last event's end:
//     z_n = (m_w - m_r)^T C_n^-1 (m_w - m_r),
//     C_n = (sum_w c / n_w^2 + sum_r c / n_r^2) gamma W / 2  +  e_n V  +  D,
// V the variance of tau_hat's white noise (the motion capture's noise passed straight
// through; the load's inversion turns it into a difference that telescopes over a window:
// the window's and the reference's v-part has e_n = [1 / n_w^2 + (a / n_w + 1 / n_r)^2 +
// a^2 / n_r^2] / (1 - a)^2 + (n_w - 1) / n_w^2 + (n_r - 1) / n_r^2),
// D the load model: per coordinate the variance a contact-free comparison at rest has
// beyond the noise, fitted on the calibration log (FitLoadModel; without one, 2 (Sigma -
// gamma W / 2), what the posture's bias could change by). Windows and references hold u
// constant (the test compares nothing across a change of input): a block in which
// u changed ends them (a step of u moves the model's expected torque before the arm, a load
// change no contact made). The GLR statistic is G = max_n z_n; G > threshold declares
// a contact, whose onset t_start is the start of the winning window (the GLR's estimate of
// the change time), detected at the block's end t_detect. The onset's change m_w - m_r is the
// contact's level mu (in the load) and m_r its baseline.
//
// Release (CUSUM). While in contact, each block's mean x (minus the baseline) is tested
// between "still at mu" and "back at the baseline" with the log-likelihood ratio
//     s = mu^T C_x^-1 (mu / 2 - x),  C_x = (c_block / n_b^2 + c_r / n_r^2) gamma W / 2 + D,
//     S = max(0, S + s);
// S > release_threshold ends the event; its end t_end is the start of the first block of the
// run with S > 0 (the CUSUM's change-time estimate), known at the decision, one to a few
// blocks later (the end latency). While S = 0, mu follows the contact's level (an exponential
// mean over level_time), so a force that grows or shrinks while held is tracked.
//
// Regimes. A sample is in motion for motion_settle s after a change of u, after a release
// (the arm springs back) and at a log's start; the onset threshold there is its own. After a
// release the next reference starts motion_settle later; an event open max_event_duration s
// ends.
//
// The false-event rate. Without calibration the threshold is the chi-square quantile that
// makes the per-window exceedance probability false_event_rate x block / (60 x windows) (a
// union bound over the windows, exact for white noise and a correct covariance).
// Calibrated (CalibrateChangeThreshold, below) from the count of events on a contact-free
// log, at rest and in motion separately: per regime the threshold whose count per minute is
// the rate set (the counts' exponential tail where the log is too short), never below the
// union bound (ApplyChangeCalibration, estimator_settings.h).
//
// Online: allocation-free after construction except when an event is declared (the events
// vector). CHECKs sizes.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimation/contact_detector.h"

namespace softdob {

// The load model is a variance per coordinate, fitted on the contact-free comparisons at
// rest. It has no feature of q: a contact moves the arm, and a model that let the motion of q
// explain a change of load would explain the contact away (measured on the tuning seed: the
// soft arm's pushes fell from G = 28-95 to 7-20 with q's speed and acceleration as features).
// Windows hold u constant, so a change of u is no feature either; the arm's own motion after
// one is the motion regime's, with its own threshold.

// The onset windows' count, and the union-bound threshold: the chi-square(nq) quantile
// with probability false_event_rate x block / (60 x windows) per window (exact for white
// noise and a correct covariance; the floor of a calibrated threshold).
int OnsetWindows(const DetectorOptions& o);
double UnionBoundThreshold(const DetectorOptions& o, int nq);
// e_n of the header: the white-noise variance's weight in a window of nw samples against a
// contiguous reference of nr, at a = exp(-gamma h).
double WhiteNoiseWeight(double a, double nw, double nr);

class ChangeTest {
 public:
  // CHECKs nq >= 1; options must be valid (DetectorOptions::IsValid).
  ChangeTest(int nq, const DetectorOptions& options);
  void Reset();
  // One sample (the detector's: time increasing, tau_hat, cov = Sigma, noise_cov = gamma W / 2,
  // gamma, d2 = the per-sample statistic). Sets out->in_contact, event_declared, event_ended,
  // change_statistic, release_statistic.
  void Step(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u, const Eigen::VectorXd& tau_hat,
            const Eigen::MatrixXd& cov,
            const Eigen::MatrixXd& noise_cov, double gamma, double d2, DetectorSample* out);
  void Finish();
  const std::vector<ContactEvent>& events() const { return events_; }
  // Collects, for every onset window tested at rest from now on, its squared difference
  // beyond the noise per coordinate (FitLoadModel's input; null: stop).
  void CollectRows(std::vector<Eigen::VectorXd>* rows) { rows_ = rows; }
  // The onset threshold on G at rest and in motion.
  double threshold() const { return threshold_; }
  double motion_threshold() const { return motion_threshold_; }
  // Whether the last sample counted as motion (u changed less than motion_settle ago).
  bool moving() const { return moving_; }
  int windows() const { return static_cast<int>(window_blocks_.size()); }

 private:
  struct Block;
  void CloseBlock(double t, const Eigen::MatrixXd& cov, const Eigen::MatrixXd& noise_cov, double gamma,
                  DetectorSample* out);
  // Sums of blocks [newest - skip - count + 1, newest - skip] no older than ref_from_:
  // returns the blocks used.
  struct Sums {
    Eigen::VectorXd l;  // the sum of the load
    double c = 0.0, n = 0.0;  // of c_k and the samples
  };
  int SumBlocks(int skip, int count, Sums* s) const;
  void TestOnset(double t, DetectorSample* out);
  void TestRelease(double t, DetectorSample* out);
  void Declare(double t, double t_start, const Eigen::VectorXd& level, const Eigen::VectorXd& base,
               double base_c);
  void UpdatePeak(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& tau_hat, const Eigen::MatrixXd& cov,
                  double d2);

  int nq_;
  DetectorOptions o_;
  double threshold_ = 0.0, motion_threshold_ = 0.0;
  bool moving_ = false;
  double last_input_change_ = -1e300;
  Eigen::VectorXd u_last_;
  std::vector<int> window_blocks_;
  int reference_blocks_ = 0, min_reference_blocks_ = 0, capacity_ = 0;
  // The ring of closed blocks: per block the sums of l and c_k, the sample count, the start
  // time, whether u changed in it.
  Eigen::MatrixXd sum_l_;
  Eigen::VectorXd sum_c_, count_, t0_;
  std::vector<bool> changed_;  // u changed within the block: no window or reference spans it
  bool cur_changed_ = false;
  std::vector<Eigen::VectorXd>* rows_ = nullptr;
  bool has_model_ = false;
  int newest_ = -1, closed_ = 0;
  // The block being filled.
  Eigen::VectorXd cur_l_;
  double cur_c_ = 0.0, cur_t0_ = 0.0;
  int cur_n_ = 0;
  int samples_per_block_ = 0;
  bool started_ = false;
  double t_last_ = 0.0;
  Eigen::VectorXd tau_last_;
  // Blocks that start before ref_from_ [s] (the last event's end) are not used.
  double ref_from_ = -1e300;
  // Contact state.
  bool contact_ = false;
  Eigen::VectorXd mu_, base_;
  Sums sw_, sr_, sb_;  // window, reference, block
  double base_c_ = 0.0, base_e_ = 0.0, cusum_ = 0.0, last_zero_ = 0.0;
  bool has_white_ = false;
  double a_ = 0.0, step_ = 0.0;  // exp(-gamma h) and h at the last sample
  // Scratch.
  Eigen::MatrixXd w_, d_, c_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd lw_, lr_, diff_, v_;
  std::vector<ContactEvent> events_;
  ContactEvent pending_;  // reused buffers of the event being declared
};

// The onset threshold calibrated on contact-free data: counts[i] events over `minutes` of
// contact-free time at threshold thresholds[i] (increasing). Below the largest count events
// merge (a low threshold keeps them open), so only the tail from the largest count on is
// used. For the rate r [1/min] with r x minutes >= 1: the smallest tail threshold whose count
// is at most r x minutes (log-linear between grid points, a count of 0 as 0.5); below one
// event, the exponential tail log count = a - h / beta fitted by least squares to the
// tail's counted points (a chi-square tail's beta = 2 from the last one when fewer than 2).
struct ChangeCalibration {
  std::vector<double> thresholds;
  // Events and minutes at rest and in motion (DetectorTrace::moving at the detection).
  std::vector<int> counts, motion_counts;
  double minutes = 0.0, motion_minutes = 0.0;
  // tau_hat's white noise per coordinate [N^2] (EstimateWhiteNoise) and the load model
  // (FitLoadModel), counted with; the model's inputs.
  int inputs = 0;
  Eigen::VectorXd white_noise;
  Eigen::MatrixXd load_model;
  // The test's settings it was counted with (a calibration holds for these only).
  double block = 0.0, min_window = 0.0, max_window = 0.0, reference_window = 0.0, min_reference = 0.0,
         release_threshold = 0.0, level_time = 0.0;
  // Whether `o`'s change-test settings are the ones counted with.
  bool Matches(const DetectorOptions& o) const;
  bool empty() const { return thresholds.empty(); }
  // The thresholds at rest and in motion for rate r [1/min] > 0 (CHECKed), each from its
  // regime's counts (a regime with under 0.1 min takes the other's; neither: the grid's
  // top); *extrapolated (optional): true when a tail fit, not a count, gave one.
  std::pair<double, double> ThresholdFor(double rate, bool* extrapolated = nullptr) const;
  double motion_settle = 0.0;  // [s] the motion flag's settle time counted with
};

// A contact-free run's detector inputs, one row per accepted sample.
struct DetectorTrace {
  std::vector<double> t, gamma;
  Eigen::MatrixXd q, u, tau_hat;      // N x nq, N x nu, N x nq
  std::vector<Eigen::MatrixXd> cov;   // N of nq x nq: Sigma
  Eigen::MatrixXd noise_intensity;    // W (the noise covariance is gamma W / 2)
};

// tau_hat's white (sample-to-sample) noise variance per coordinate [N^2], from the
// robust (median) second moment of its second differences: for tau_hat = x + v, x the
// observer's Ornstein-Uhlenbeck response (covariance gamma W / 2 = noise_cov) and v white,
// E (d2 tau)^2 = 6 v + 2 (1 - a^2) x's variance. Motion's steps are outliers the median
// ignores.
Eigen::VectorXd EstimateWhiteNoise(const DetectorTrace& trace);

// The load model (nq x 1, DetectorOptions::load_model): per coordinate the mean of the
// comparisons' excess, clipped at 0. Fewer than 10: zeros.
Eigen::MatrixXd FitLoadModel(const std::vector<Eigen::VectorXd>& excess, int nq);

// Counts the change test's events on the trace after t_from [s] at `points` thresholds
// spaced geometrically from the per-sample chi-square 0.9 quantile up to 3x the largest
// G seen; `options` gives the test's windows (its threshold is replaced).
ChangeCalibration CalibrateChangeThreshold(const DetectorTrace& trace, const DetectorOptions& options,
                                           double t_from, int points = 48);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_CHANGE_TEST_H_
