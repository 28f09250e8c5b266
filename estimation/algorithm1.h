#ifndef SOFTDOB_ESTIMATION_ALGORITHM1_H_
#define SOFTDOB_ESTIMATION_ALGORITHM1_H_

// The paper's Algorithm 1: training the learned observer's Psi_hat online.
//     while training:
//       run the observer (eq. 14) on (t, q, u)
//       if the observer is at steady state: append {q, tau_hat + Psi_hat(q)} to the GP
// At a contact-free steady state tau_hat = Psi(q) - Psi_hat(q), so the appended target
// tau_hat + Psi_hat(q) is the model error Psi(q) itself.
// Line 5 of the printed algorithm reads ||qhat|| < eps; the intent (text of Sec. IV) is
// steady state, so the test here is
//     ||qhat'|| < qhat_dot_threshold  AND  ||u - u_hold||_inf <= u_tolerance
// continuously for dwell_time seconds (u_hold: u at the start of the window). With
// measurement noise qhat' = D^-1 r(q, u) + c gamma (q - qhat) carries the noise of K q
// (on the twin: 0.2 mm mocap noise gives ||qhat'|| ~ 3e-3 m/s), so qhat' may first pass
// a first-order low-pass filter of time constant qhat_dot_filter_time (0: raw).
// The test does not by itself say that tau_hat has converged: after the arm settles,
// ||qhat'|| ~ ||tau_hat - tau_final|| / ||D||, tiny when D is large (the arm's D ~ 500 N s/m),
// so the dwell time should cover the observer's settling, a few 1/gamma. After an
// append the dwell window restarts, so a long hold yields one sample per dwell_time, up to
// max_appends_per_hold per constant-input hold (a change of u beyond u_tolerance starts a
// new hold).
//
// The GP: inputs q (GpInput::kQ) or (q, u) (kQU), outputs nq. Until it holds
// initial_fit_samples samples the trainer buffers them (Psi_hat = 0), then fits the
// hyperparameters once (MultiOutputGp::Fit); later samples go in by rank-one update
// (MultiOutputGp::Append); Refit() re-optimises the hyperparameters on request.
// Outside the training phase (set_training(false)) nothing is appended: the trainer is
// then just the learned observer.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "estimation/disturbance_observer.h"
#include "estimation/learned_observer.h"
#include "learning/multi_output_gp.h"

namespace softdob {

struct Algorithm1Options {
  double qhat_dot_threshold = 1e-4;  // eps on ||qhat'|| [m/s]
  double dwell_time = 2.0;           // [s] the test must hold this long
  double qhat_dot_filter_time = 0.0; // [s] low-pass of qhat' before the test (0: none)
  double u_tolerance = 1.0;          // [units of u] (Pa on the twin)
  int max_appends_per_hold = 1;      // >= 1
  int initial_fit_samples = 2;       // >= 2: first Fit after this many samples
  // Priors of the GP fit from the measurement noise of q (issue 19; empty: none). With
  // q_noise_sd (nq values [m], e.g. EstimateWhiteNoiseSd of the log's q) the length scales
  // of q inputs are floored at length_scale_noise_factor x q_noise_sd (an ARD fit on a few
  // noisy steady states otherwise can pick length scales below the noise, and Psi_hat(noisy
  // q) then jumps between samples), and output j's noise variance at the part of the
  // target's noise that q's noise alone puts there, (gamma0 D diag(sd^2) D gamma0)_jj
  // (tau_hat = gamma0 D (q - qhat) passes q's noise through unfiltered).
  // Applied when the trainer makes its GP (not to a GP passed to its constructor).
  std::vector<double> q_noise_sd;
  double length_scale_noise_factor = 3.0;  // > 0
  GpInputOptions inputs;
  learning::GpOptions gp;
  bool IsValid(std::string* error) const;
};

struct TrainingSample {
  double t = 0.0;
  Eigen::VectorXd q, u;   // nq, nu
  Eigen::VectorXd x, y;   // GP input and target (tau_hat + Psi_hat(q))
};

enum class TrainerEvent {
  kNone,          // sample processed, nothing appended
  kAppended,      // a sample was appended (or buffered before the first fit)
  kFitted,        // the sample completed the initial set: hyperparameters fitted
  kRejected,      // the observer rejected the sample (see last_status())
};

class Algorithm1Trainer {
 public:
  // The observer is eq. (14) with constant gain gamma0 > 0 [1/s] (the paper's arm: 0.5).
  // Throws InputError on invalid options. If gp is non-null it is the starting Psi_hat
  // (continued training; its options are then used, options.gp ignored).
  Algorithm1Trainer(const Model& model, double gamma0, const Algorithm1Options& options,
                    std::shared_ptr<learning::MultiOutputGp> gp = nullptr);

  UpdateStatus Reset(double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& u0);
  // One sample through the observer and the steady-state test (sizes CHECKed).
  TrainerEvent Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u);

  void set_training(bool training) { training_ = training; }
  bool training() const { return training_; }
  // Refits the GP hyperparameters on all samples (first Fit if still buffering and there
  // are >= 2 samples). Returns false when there is nothing to fit or when the fit failed
  // (some output had no usable start, MultiOutputFitSummary::success(); the GP then keeps
  // that output's initial hyperparameters).
  bool Refit(learning::MultiOutputFitSummary* summary = nullptr);

  bool at_steady_state() const { return steady_; }
  // The steady-state test's state after the last Update: the (filtered) ||qhat'||, whether
  // it was quiet (||qhat'|| < eps with u held), and the number of holds begun so far (a
  // change of u beyond u_tolerance begins one).
  double qhat_dot_norm() const { return qhat_dot_filtered_.norm(); }
  bool quiet() const { return quiet_; }
  int hold_index() const { return hold_index_; }
  UpdateStatus last_status() const { return last_status_; }
  const std::vector<TrainingSample>& samples() const { return samples_; }
  const std::shared_ptr<learning::MultiOutputGp>& gp() const { return gp_; }
  DisturbanceObserver* observer() { return observer_.get(); }
  const Estimate& estimate() const { return observer_->estimate(); }
  GpCorrection* correction() { return correction_.get(); }
  const Algorithm1Options& options() const { return options_; }

 private:
  Model model_;
  Algorithm1Options options_;
  std::shared_ptr<learning::MultiOutputGp> gp_;
  std::shared_ptr<GpCorrection> correction_;
  std::unique_ptr<DisturbanceObserver> observer_;
  bool training_ = true;
  bool steady_ = false;
  bool quiet_ = false;
  int hold_index_ = 0;
  double window_start_ = 0.0;
  bool in_window_ = false;
  Eigen::VectorXd u_hold_;
  int appends_this_hold_ = 0;
  UpdateStatus last_status_ = UpdateStatus::kNotReset;
  std::vector<TrainingSample> samples_;
  Eigen::VectorXd psi_, x_;
  Eigen::VectorXd qhat_dot_filtered_;
  double t_last_ = 0.0;
};

// Per column of x (N x n, N >= 3, a log's q at a steady sample rate): the standard deviation
// of its white measurement noise, 1.4826 MAD(second differences) / sqrt(6). The second
// difference of white noise has variance 6 sd^2, that of smooth motion is O(h^2 q''), and
// the median ignores the steps of a hold program.
std::vector<double> EstimateWhiteNoiseSd(const Eigen::MatrixXd& x);

// Why a constant-input hold of the training log did or did not give a sample (issue 19:
// softdob_learn_psi's summary.json, holds). Holds are split where the trainer splits them:
// a change of u beyond u_tolerance, or an observer reset (a rejected sample, a gap).
struct HoldDiagnostic {
  double t_start = 0.0, t_end = 0.0;  // first and last row of the hold [s]
  int appended = 0;                   // samples appended in it
  double qhat_dot_end = 0.0;          // filtered ||qhat'|| at its last row [m/s]
  double qhat_dot_min = 0.0;          // its smallest filtered ||qhat'|| [m/s] (inf, null in JSON: no row tested)
  double longest_quiet = 0.0;         // longest run with ||qhat'|| < eps [s]
  std::string reason;                 // "steady", "shorter than the dwell", ...
};

// Runs Algorithm 1 over a whole log (t N, q N x nq, u N x nu) in the training phase.
// Issue 19's scale-free steady-state threshold: eps from the log's own motion instead of an
// absolute m/s. The trainer's observer and filter run over the log with training off
// (nothing appended); of the filtered ||qhat'|| of every row after each reset's first
// 5 / gamma0 s (the observer's own transient), the median is the level at rest (a training
// log holds still most of the time: the mocap noise through the observer and the filter,
// plus the slow tail of each settle), and
//   eps = kSteadyStateRestMultiple x median,
// 3 so that a hold's quiet rows clear their own spread. The 99th percentile (the ramps
// between holds) is reported; separated = false (eps >= half of it) means the log is not
// mostly holds and eps from it is no test of rest: give --eps. Measured on the training logs
// (never an evaluation run): the median is 3.9-4.1e-4 m/s on the PCC twin's and both MuJoCo
// arms' 9-hold logs, their holds end at 1.6-8.8e-4, and the hand-set 3e-3 (README) and
// 3 x median both find all 9 steady states; 3 x the 10th percentile (6e-4) finds 1 and 4.
// Throws InputError when fewer than 10 rows are left.
struct SteadyStateThreshold {
  double rest = 0.0;      // median [m/s]
  double motion = 0.0;    // 99th percentile [m/s]
  double eps = 0.0;       // the threshold [m/s]
  bool separated = true;  // eps < motion / 2
  int rows = 0;           // rows the percentiles are over
};
inline constexpr double kSteadyStateRestMultiple = 3.0;
SteadyStateThreshold SteadyStateThresholdFromData(const Model& model, double gamma0,
                                                  const Algorithm1Options& options,
                                                  const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
                                                  const Eigen::MatrixXd& u);

struct TrainingResult {
  std::vector<HoldDiagnostic> holds;  // one per constant-input hold, in time order
  std::vector<TrainingSample> samples;
  std::vector<int> sample_rows;  // log row of each appended sample
  EstimateLog estimates;         // tau_hat, qhat over the log
  Eigen::VectorXi steady;        // N, 1 where the steady-state test held
  int64_t rejected = 0;
};
TrainingResult RunAlgorithm1(Algorithm1Trainer* trainer, const Eigen::VectorXd& t,
                             const Eigen::MatrixXd& q, const Eigen::MatrixXd& u);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_ALGORITHM1_H_
