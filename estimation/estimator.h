#ifndef SOFTDOB_ESTIMATION_ESTIMATOR_H_
#define SOFTDOB_ESTIMATION_ESTIMATOR_H_

// The online estimator: everything a user streaming motion capture needs, as one object.
// Per sample (t, q, u) it runs
//   1. a disturbance observer (disturbance_observer.h): eq. (11) constant gain, eq. (12)
//      variable gain, eq. (14) learned (constant gain with the GP correction Psi_hat), or
//      the gain schedule of eq. (3) from a gains file, optionally with Psi_hat added; or
//      the full-dynamics momentum observer on model (1) (momentum_observer.h, velocity
//      from a filtered derivative of q), optionally with Psi_hat added;
//   2. the Cartesian map f = pinv(Jc^T) tau_hat at each body point (cartesian_force.h);
//   3. with a covariance model (estimate_covariance.h): the predicted covariance of tau_hat
//      (Theorem 3's gamma W / 2 + the GP's variance + a model-error term) and of each f_hat;
//   4. the contact detector (contact_detector.h) on tau_hat and that covariance (its end
//      test on the noise part gamma W / 2 alone: a posture's bias cancels in the change of
//      the load against its pre-contact level);
//   5. when an event ends, its localisation (localisation.h): the segment, point and force
//      that explain the contact's own part of tau_hat at the event's peak.
//
//   softdob::EstimatorOptions o;
//   o.observer = softdob::ObserverKind::kConstant;  o.gamma0 = 10;
//   o.covariance = calibrated.model;                 // enables 3-5
//   softdob::Estimator est(model, o);
//   for (each sample) {
//     const softdob::EstimatorOutput& out = est.Update(t, q, u);
//     out.estimate->tau_hat; out.tau_cov; out.forces[0].force; out.detection.in_contact;
//     if (out.closed_event >= 0) use(est.events()[out.closed_event]);
//   }
//   est.Finish();  // closes and localises an event still open at the end
//
// The first Update after construction or Reset() initialises the observer at that sample
// (qhat = q, tau_hat = 0). Update is allocation-free after the first call, except at a sample
// that declares an event (the detector's event list grows) or ends one (the localisation
// solve and the stored event allocate); tested in tests/estimation/allocation_test.cc.
// softdob_estimate (estimation/tools/) is this object over a log file;
// CalibrateEstimatorCovariance gives the covariance model from a contact-free log run
// through the same observer.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimation/cartesian_force.h"
#include "estimation/contact_detector.h"
#include "estimation/disturbance_observer.h"
#include "estimation/estimate_covariance.h"
#include "estimation/gain_schedule.h"
#include "estimation/learned_observer.h"
#include "estimation/localisation.h"
#include "estimation/momentum_observer.h"
#include "learning/multi_output_gp.h"
#include "problems/robot_model.h"

namespace softdob {

enum class ObserverKind {
  kConstant,  // eq. (11): gamma = gamma0
  kVariable,  // eq. (12): third-order filter of q, gamma = gamma0 / (2 (1 + ||w eta3||^2))
  kLearned,   // eq. (14) (sign corrected): constant gain gamma0 with Psi_hat from `gp`
  kSchedule,  // eq. (3) with the gains `schedule` (softdob_tune's gains.yaml); + Psi_hat with `gp`
  // The generalised-momentum observer on model (1) (momentum_observer.h): gain gamma0,
  // qd from the filtered derivative `velocity_filter` of q; + Psi_hat with `gp`. Needs the
  // segment masses; for arms whose inertial forces matter (softdob_identify says when).
  kMomentum,
};
const char* ObserverKindName(ObserverKind kind);
// "constant", "variable", "learned", "schedule", "momentum"; throws InputError (field "observer") else.
ObserverKind ParseObserverKind(const std::string& name);

// A point on the body where the force is mapped: segment (0-based, base to tip) and the
// fraction s in [0, 1] along it.
struct BodyPoint {
  int segment = 0;
  double s = 1.0;
};

// The covariance the localiser weighs the contact's part of tau_hat with:
enum class LocalisationCovariance {
  // (1 + d^2) gamma W / 2: the noise of the peak and the baseline (issue 8). Where the model
  // error dominates the residual chi2 is far above chi-square's scale (4-30 on the demo's
  // pole run, 0.2-100 on the first-day run, 1e5-1e6 on the arm issue 22 reports), so the
  // ambiguity threshold (1) rarely means what it says; LocalisedEvent::predicted scores
  // the same solution under kPredicted's covariance.
  kNoise,
  // kNoise + 2 Sigma_model: the posture's bias at the two postures (the contact moves the
  // arm) as two independent draws.
  kNoiseAndModelError,
  // Sigma(t_peak) + d^2 gamma W / 2: the predicted covariance of tau_hat at the peak, the
  // one the detector's statistic uses (noise, GP variance, model error, motion term), plus
  // the baseline's noise (issue 22): chi2 on the scale of chi-square(nq - 4), so that the
  // ambiguity threshold and the proximal test mean what they say.
  kPredicted,
};
const char* LocalisationCovarianceName(LocalisationCovariance c);

struct EstimatorOptions {
  ObserverKind observer = ObserverKind::kConstant;
  double gamma0 = 10.0;      // [1/s] > 0: kConstant, kLearned, kVariable's gamma0
  double pole = 10.0;        // kVariable: p [1/s] > 0
  double weight = 10.0;      // kVariable: w [s^2/m] >= 0
  GainScheduleParams schedule;  // kSchedule
  FilteredDerivativeOptions velocity_filter;  // kMomentum: qd from q
  // The GP of Psi_hat (softdob_learn_psi's gp.yaml, learning/gp_io.h): required for
  // kLearned, optional for kSchedule and kMomentum, not used otherwise (an error).
  std::shared_ptr<learning::MultiOutputGp> gp;
  GpInputOptions gp_inputs;
  ObserverOptions observer_options;  // sample hold between samples
  CartesianMapOptions map;
  std::vector<BodyPoint> points;     // empty: the tip of each segment
  // The covariance model of tau_hat without contact: enables covariance, detection and
  // localisation. From CalibrateEstimatorCovariance or a file written from one.
  std::optional<TauCovarianceModel> covariance;
  DetectorOptions detector;
  bool localise = true;              // localise each event when it ends
  // The localisation's covariance of the contact's own part of tau_hat (the peak minus the
  // decayed baseline, decay d = exp(-int gamma)); the localiser's chi2 and its ambiguity
  // and proximal tests are on the scale this sets (LocalisationCovariance).
  LocalisationCovariance localisation_covariance = LocalisationCovariance::kNoise;
  LocalisationOptions localisation;
  // Empty when valid for `model` (sizes of the GP and the covariance, ranges), else what is
  // wrong, naming the field.
  std::string Validate(const Model& model) const;
};

// An event of the detector with its localisation (when EstimatorOptions::localise).
struct LocalisedEvent {
  ContactEvent event;
  bool localised = false;
  Localisation localisation;
  // The covariance the localisation used: the contact's own part of tau_hat is the peak
  // minus the decayed baseline, so the posture's bias cancels and the noise of the two
  // samples stays: EstimatorOptions::localisation_covariance [N^2].
  Eigen::MatrixXd contact_cov;
  // The same solution (segment, point, force: those of `localisation`) scored under the
  // predicted covariance Sigma(t_peak) + d^2 gamma W / 2 whatever contact_cov was (issue
  // 22): chi2 on the scale of chi-square(dof), its p-value, and whether the runner-up is
  // within ambiguity_chi2 on that scale (ContactLocaliser::Score). With kPredicted,
  // predicted.chi2 == localisation.best.chi2 and predicted.ambiguous == localisation.ambiguous.
  LocalisationScore predicted;
};

struct EstimatorOutput {
  double t = 0.0;
  UpdateStatus status = UpdateStatus::kNotReset;  // not kOk: the estimate is held
  const Estimate* estimate = nullptr;  // the observer's (tau_hat, qhat, gamma, ...)
  std::vector<CartesianForce> forces;  // one per body point, in EstimatorOptions order
  // With a covariance model:
  bool has_covariance = false;
  Eigen::MatrixXd tau_cov;                 // nq x nq [N^2]
  std::vector<Eigen::Matrix3d> force_cov;  // per body point [N^2]
  DetectorSample detection;
  // Index into Estimator::events() of the event that ended at this sample, or -1.
  int closed_event = -1;
};

class Estimator {
 public:
  // Throws InputError when options.Validate(model) fails.
  Estimator(const Model& model, const EstimatorOptions& options);
  ~Estimator();
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;

  // Forgets every sample and event; the next Update initialises the observer.
  void Reset();
  // One sample: t [s] increasing, q (nq) [m], u (nu). Sizes are CHECKed; a sample the
  // observer rejects (NaN, non-increasing t, ...) is reported in status and holds every
  // output (estimate, forces, covariance, detection): the map, the covariance and the
  // detector see accepted samples only. Before the first accepted sample the forces are
  // zero with rank 0.
  const EstimatorOutput& Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u);
  // End of the stream: closes an open event at the last sample and localises it. Returns
  // the index of the event it closed, or -1.
  int Finish();

  const std::vector<LocalisedEvent>& events() const { return events_; }
  // The observer of eqs. (3)/(11)/(12)/(14); nullptr for kMomentum.
  const DisturbanceObserver* observer() const { return observer_.get(); }
  // The momentum observer (kMomentum), else nullptr.
  const MomentumObserver* momentum_observer() const { return momentum_.get(); }
  // What the observer is, in words (gain, filter, correction).
  std::string DescribeObserver() const;
  const ContactDetector* detector() const { return detector_.get(); }
  const EstimatorOptions& options() const { return options_; }
  const std::vector<BodyPoint>& points() const { return points_; }
  const Model& model() const { return model_; }
  int64_t rejected_samples() const { return rejected_; }
  int64_t samples() const { return samples_; }

 private:
  void MapForces(const Eigen::VectorXd& q, const Estimate& e);
  void PredictCovariance(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const Estimate& e);
  int CollectClosedEvents();
  // The covariance of an event's contact part of tau_hat of the given kind.
  Eigen::MatrixXd ContactCovariance(const ContactEvent& event, LocalisationCovariance kind) const;

  Model model_;
  EstimatorOptions options_;
  std::vector<BodyPoint> points_;  // resolved: the tips when options_.points is empty
  // The observer's step on one sample (whichever kind), and its estimate.
  UpdateStatus StepObserver(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& u);
  const Estimate& CurrentEstimate() const;

  std::unique_ptr<DisturbanceObserver> observer_;  // or
  std::unique_ptr<MomentumObserver> momentum_;
  Estimate momentum_estimate_;  // momentum_'s output as an Estimate (qhat = q, qhat_dot = qd_f)
  std::shared_ptr<GpCorrection> gp_correction_;
  CartesianForceMapper mapper_;
  ForceCovarianceWorkspace force_ws_;
  std::unique_ptr<TauCovariancePredictor> predictor_;
  std::unique_ptr<MotionFeatures> motion_;  // the covariance's motion term, when it has one
  Eigen::MatrixXd noise_cov_;  // gamma W / 2 at the sample's gain: the detector's end test
  std::unique_ptr<ContactDetector> detector_;
  std::unique_ptr<ContactLocaliser> localiser_;
  std::vector<LocalisedEvent> events_;
  EstimatorOutput out_;
  bool first_ = true;
  int64_t rejected_ = 0, samples_ = 0;
};

// The observer of EstimatorOptions (a fresh instance); *correction gets the GP correction
// of a learned observer (nullptr otherwise), whose variance the covariance model uses.
// CHECKs that the kind is not kMomentum (MakeEstimatorMomentumObserver).
std::unique_ptr<DisturbanceObserver> MakeEstimatorObserver(
    const Model& model, const EstimatorOptions& options,
    std::shared_ptr<GpCorrection>* correction);
// The same for kMomentum (CHECKed).
std::unique_ptr<MomentumObserver> MakeEstimatorMomentumObserver(
    const Model& model, const EstimatorOptions& options,
    std::shared_ptr<GpCorrection>* correction);

// Calibrates the covariance model on a contact-free log (t, q, u: rows) run through the
// estimator's observer: Theorem 3's noise term at the run's mean gain, the GP's variance
// along the run, the model-error term and (calibration.motion_term) the motion term, its
// features from options.velocity_filter (estimate_covariance.h). *rejected (optional) gets
// the samples the observer rejected. Throws InputError when the log cannot calibrate.
CovarianceCalibration CalibrateEstimatorCovariance(
    const Model& model, const EstimatorOptions& options, const Eigen::VectorXd& t,
    const Eigen::MatrixXd& q, const Eigen::MatrixXd& u,
    const CovarianceCalibrationOptions& calibration, int64_t* rejected = nullptr);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_ESTIMATOR_H_
