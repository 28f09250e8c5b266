#ifndef SOFTDOB_ESTIMATION_ESTIMATE_COVARIANCE_H_
#define SOFTDOB_ESTIMATION_ESTIMATE_COVARIANCE_H_

// The predicted covariance of the observer's estimate without contact (issues 8, 18):
//     Sigma(q, u) = gamma W / 2  +  kappa diag(var_GP(q, u))  +  Sigma_model
//                   + diag(c_v) (h_v - f_v)+ + diag(c_a) (h_a - f_a)+               [N^2]
//  - gamma W / 2: Theorem 3, the stationary variance of tau_hat for white noise of
//    intensity W (nq x nq, N^2 s) in the model (13), at the observer's gain gamma;
//  - var_GP: the GP's predictive variance of Psi_hat at the current input (the latent
//    variance, learning/multi_output_gp.h), the uncertainty of the learned correction,
//    scaled by kappa in [0, 1]: a GP fitted to a handful of steady states (9 on the twin)
//    reverts to its prior variance away from them, which overstates the actual error
//    there several times; kappa is fitted on the contact-free data (below);
//  - Sigma_model: what is left of the contact-free error: Psi - Psi_hat beyond the GP's
//    own variance, and the quasi-static model's transient cross-talk (eq. 2 neglects
//    inertia), a constant diagonal matrix: what is left AT REST;
//  - the motion term (issue 18): the part of tau_hat that motion produces and the model
//    does not explain: the quasi-static observers' dynamic cross-talk (eq. 2 neglects
//    B qdd + C qd, which the observer passes through its filter), the damping's error, and
//    for any observer the arm's unmodelled dynamics. Two features of the measured posture
//    only (no velocity sensor; MotionFeatures below): the filtered speed and acceleration,
//        h_v = LP_gamma(||qd_f||^2) [m^2/s^2],  h_a = LP_gamma(||qdd_f||^2) [m^2/s^4],
//    qd_f, qdd_f from the FilteredDerivative of q (momentum_observer.h: qdd_f = w^2 (q - y)
//    - 2 zeta w qd_f) and LP_gamma the first-order low-pass at the observer's gain (the
//    observer's memory: cross-talk lingers ~1/gamma after the motion stops); (.)+ the part
//    above the features' floor at rest f (q noise alone gives a filtered speed and
//    acceleration: their median over the calibration's settled holds). c_v, c_a >= 0 per
//    coordinate, fitted on contact-free MOTION of the calibration log (below).
// All three come from contact-free data (CalibrateTauCovariance): a calibration log run
// through the same observer, never the log that is then evaluated.
// The Cartesian force f = P tau_hat, P = pinv(Jc^T) (cartesian_force.h, 3 x nq, linear in
// tau_hat) carries Sigma_f = P Sigma P^T.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "estimation/cartesian_force.h"
#include "estimation/change_test.h"
#include "estimation/learned_observer.h"
#include "estimation/momentum_observer.h"  // FilteredDerivative

namespace softdob {

struct TauCovarianceModel {
  double gamma = 0.0;                // [1/s] the gain the calibration ran at
  Eigen::MatrixXd noise_intensity;   // W, nq x nq [N^2 s]
  Eigen::MatrixXd model_error;       // Sigma_model, nq x nq [N^2]
  bool use_gp_variance = true;       // add var_GP when a GP is given
  double gp_variance_scale = 1.0;    // kappa in [0, 1]
  // The motion term: nq x 2 (columns c_v [N^2 s^2/m^2], c_a [N^2 s^4/m^2]), or empty (none),
  // and the velocity filter its features were computed with.
  Eigen::MatrixXd motion_gain;
  Eigen::Vector2d motion_floor = Eigen::Vector2d::Zero();  // (f_v, f_a) [m^2/s^2, m^2/s^4]
  FilteredDerivativeOptions motion_filter;
  // The change test's event counts on the calibration log (change_test.h; empty: none).
  ChangeCalibration change;
  bool has_motion_term() const { return motion_gain.size() > 0; }
  int nq() const { return static_cast<int>(model_error.rows()); }
  // Sizes, symmetry (1e-9 relative), finiteness, PSD of W and Sigma_model (eigenvalues >=
  // -1e-12 relative), and gamma W / 2 + Sigma_model positive definite.
  bool IsValid(std::string* error) const;
};

// Sigma at gain gamma [1/s] with GP variance gp_var (nq, or empty for none) into cov;
// motion (2: h_v, h_a) adds the motion term when the model has one (empty: at rest).
void CalcTauCovariance(const TauCovarianceModel& model, double gamma,
                       const Eigen::VectorXd& gp_var, Eigen::MatrixXd* cov);
void CalcTauCovariance(const TauCovarianceModel& model, double gamma,
                       const Eigen::VectorXd& gp_var, const Eigen::Vector2d& motion,
                       Eigen::MatrixXd* cov);

// The motion features (h_v, h_a) above, online from q alone. Allocation-free after
// construction; the first Update starts the filter at rest on q (h = 0).
class MotionFeatures {
 public:
  MotionFeatures(int nq, const FilteredDerivativeOptions& filter);
  void Reset() { started_ = false; h_.setZero(); }
  // Sample (t, q) with the observer's gain gamma [1/s] at it; t increasing (CHECKed).
  const Eigen::Vector2d& Update(double t, const Eigen::VectorXd& q, double gamma);
  const Eigen::Vector2d& features() const { return h_; }
  const Eigen::VectorXd& velocity() const { return filter_.qd(); }

 private:
  FilteredDerivative filter_;
  bool started_ = false;
  double t_ = 0.0;
  Eigen::Vector2d h_ = Eigen::Vector2d::Zero();
};

// Online: Sigma(q, u) for each sample, next to DisturbanceObserver::estimate().
// Allocation-free after the first call. gp may be null (then var_GP = 0).
class TauCovariancePredictor {
 public:
  // CHECKs model.IsValid and sizes.
  TauCovariancePredictor(const TauCovarianceModel& model, std::shared_ptr<GpCorrection> gp);
  // cov (nq x nq) at (q, u) and the observer's current gain [1/s].
  void Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& u, double gamma,
            Eigen::MatrixXd* cov);
  // With the motion features (h_v, h_a) of the sample (MotionFeatures).
  void Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& u, double gamma,
            const Eigen::Vector2d& motion, Eigen::MatrixXd* cov);
  // The GP's variance at the last Calc (zeros without a GP).
  const Eigen::VectorXd& gp_variance() const { return gp_var_; }
  const TauCovarianceModel& model() const { return model_; }

 private:
  TauCovarianceModel model_;
  std::shared_ptr<GpCorrection> gp_;
  Eigen::VectorXd gp_mean_, gp_var_;
};

struct CovarianceCalibrationOptions {
  // [s] skipped at the start of the log (the observer converging from tau_hat = 0);
  // <= 0: 5 / gamma.
  double settle_time = -1.0;
  // Noise term: windows where u has stayed within u_tolerance of its value at the start of
  // the window ("holds"), from hold_settle_time after the hold began (<= 0: 5 / gamma) to
  // its end, if that is at least min_window long (<= 0: 4 / gamma).
  double hold_settle_time = -1.0;
  double min_window = -1.0;
  // [units of u] >= 0. softdob_estimate's --calibration_u_tolerance=0 sets it from the
  // log (input_scales.h: 1e-3 of u's range, or 8 noise sd of a measured u).
  double u_tolerance = 1.0;
  // How kappa is chosen (CalibrateTauCovariance): true, by the calibration samples' tail
  // against chi-square(nq); false, by their Gaussian likelihood.
  bool match_tail = true;
  // The motion term (needs the features, CalibrateTauCovariance's `motion`): the log must
  // hold at least min_motion_time of motion (<= 0: 20 / gamma), counted as the time after
  // settle_time outside the settled hold windows (u moving, and the response to it); else
  // the calibration refuses the log. (Counted by the input, not by the filtered speed: on a
  // stiff, heavily damped arm the speed of a step stays near the velocity filter's noise
  // floor, and the fitted motion gains are then near zero, which is the right answer.)
  double min_motion_time = -1.0;
  // Fit the motion term (CalibrateEstimatorCovariance computes the features; false: the
  // covariance at rest only, as before issue 18, for a log of holds).
  bool motion_term = true;
  bool IsValid(std::string* error) const;
};

struct CovarianceCalibration {
  TauCovarianceModel model;
  int samples = 0;          // samples in the second moment
  int windows = 0;          // hold windows in the noise term
  double window_time = 0.0; // [s] their total length
  // Diagnostics (nq x nq, N^2): the second moment about zero of tau_hat over the samples,
  // the noise covariance gamma W / 2, the mean GP covariance, and the trace removed by
  // clipping Sigma_model to PSD.
  Eigen::MatrixXd second_moment, noise_cov, mean_gp_cov;
  double clipped_trace = 0.0;
  // sum_p log^2(rate_p / p) at the chosen kappa (match_tail; 0 without a GP).
  double tail_mismatch = 0.0;
  // The motion term: seconds of motion found (outside the settled holds) and required.
  double motion_time = 0.0, required_motion_time = 0.0;
  // The holds of the log (issue 22): runs of u within u_tolerance of their start lasting
  // at least hold_settle_time (shorter runs are motion: a ramp's samples, the steps of a
  // motion segment), the longest run [s], and the resolved settle time and shortest window
  // [s] a hold needs (a hold counts as a window when it lasts hold_settle_time + min_window).
  // short_hold_time: the settled time [s] of the holds that stayed below min_window.
  int holds = 0;
  double longest_hold = 0.0, hold_settle_time = 0.0, min_window = 0.0, u_tolerance = 0.0;
  double short_hold_time = 0.0;
};

// "K of M holds ... calibrated the noise term; at gamma = G 1/s a hold must last S s: ..."
// naming the settle time, the window and the flags that set them (softdob_estimate).
std::string HoldRequirementText(const CovarianceCalibration& c);
// A warning when the holds that fell short of the window hold more settled time than the
// windows do (the log's holds were meant to calibrate and do not, as when a 3 s settle left
// 1.99 s of 5 s holds at gamma 2: 1 of 11 counted; a motion segment's few short steps beside
// long holds do not warn), or fewer than 2 holds gave a window (the noise term then comes
// from one posture): HoldRequirementText and what to do; empty otherwise.
std::string CalibrationHoldWarning(const CovarianceCalibration& c);

// Calibrates the model from a contact-free run of the observer: t (N), u (N x nu),
// tau_hat (N x nq), gp_var (N x nq, or 0 columns without a GP), at constant gain gamma.
//  - Noise: in each hold window, the covariance of tau_hat about the window mean,
//    divided by the fraction 1 - (2 tau/T)(1 - (tau/T)(1 - e^{-T/tau})) that survives
//    removing the mean of an exponentially correlated signal (tau = 1/gamma, Theorem 3's
//    correlation; T the window length), averaged weighted by T: Sigma_noise; W =
//    2 Sigma_noise / gamma.
//  - M = mean of tau_hat tau_hat^T over all samples after settle_time (about zero, not
//    the mean: the detector tests against zero);
//  - Sigma_model(kappa) = the diagonal of M - Sigma_noise - kappa mean(diag var_GP),
//    negative entries clipped to 0. Diagonal because the model error is a bias per
//    posture and a calibration run has few postures: a full nq x nq estimate from fewer
//    than nq holds is rank deficient (on the twin it made the contact-free NEES twice its
//    expectation on new postures);
//  - with motion features (N x 2: h_v, h_a per sample, MotionFeatures along the same run;
//    0 columns: no motion term, and Sigma_model as above): Sigma_model from the settled
//    hold samples only (M at rest), the floor f = the features' median there, and per
//    coordinate i the non-negative least-squares fit over the other samples after
//    settle_time (the motion) of
//        tau_i^2 - Sigma_noise,ii - kappa var_GP,i - Sigma_model,ii = c_v,i (h_v - f_v)+
//                                                                    + c_a,i (h_a - f_a)+,
//    so at rest the prediction is the rest diagonal and in motion it grows with the speed
//    and acceleration the model does not account for. (A joint fit with the intercept free
//    let the intercept absorb the mean motion level: Sigma at rest 6x the rest moment on
//    model (1), tests/estimation/motion_covariance_test.cc.) Throws InputError when the log
//    has less motion than min_motion_time;
//  - kappa in {0, 0.05, ..., 1}: the value whose calibration samples' statistic
//    d2 = tau_hat^T Sigma^-1 tau_hat exceeds the chi-square(nq) (1 - p)-quantiles at the
//    rates closest to p for p = 10 %, 5 %, 1 % (least sum_p log^2(rate_p / p); ties: the
//    larger likelihood), options.match_tail; or (match_tail false) the largest Gaussian
//    likelihood. The likelihood is nearly flat in kappa on the twin (a 20-hold calibration:
//    13.637 per sample for every kappa in [0, 0.25]) while the tail is not (the 1 % rate
//    goes from 1.2 % to 0.4 %): the detector's false-alarm rate is a tail property, so the
//    tail picks kappa. 0: the GP variance does not help, and Sigma is the constant M.
// So the predicted Sigma matches the calibration run's second moment on average.
// Throws InputError when there are no samples or no hold window, or sizes disagree.
CovarianceCalibration CalibrateTauCovariance(const Eigen::VectorXd& t, const Eigen::MatrixXd& u,
                                             const Eigen::MatrixXd& tau_hat,
                                             const Eigen::MatrixXd& gp_var, double gamma,
                                             const CovarianceCalibrationOptions& options = {},
                                             const Eigen::MatrixXd& motion = {});

// Sigma_f = P cov_tau P^T (3 x 3) [N^2] for the force the mapper gives at (segment, s),
// P found column by column through the mapper (f is linear in tau_hat), so it is the same
// truncated or damped pseudo-inverse as the force itself.
Eigen::Matrix3d CalcForceCovariance(CartesianForceMapper* mapper, const Eigen::VectorXd& q,
                                    int segment, double s, const Eigen::MatrixXd& cov_tau);
// The same with caller-kept scratch: allocation-free after the first call.
struct ForceCovarianceWorkspace {
  Eigen::Matrix3Xd P, P_cov;
  Eigen::VectorXd e;
};
Eigen::Matrix3d CalcForceCovariance(CartesianForceMapper* mapper, const Eigen::VectorXd& q,
                                    int segment, double s, const Eigen::MatrixXd& cov_tau,
                                    ForceCovarianceWorkspace* ws);

// The NEES of an error e (nq) [N] under cov: e^T cov^-1 e (Cholesky; CHECKs PD).
double CalcNees(const Eigen::VectorXd& error, const Eigen::MatrixXd& cov);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_ESTIMATE_COVARIANCE_H_
