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
//   5. per event, its contact load (contact_load.h: the observer's output with its own
//      dynamics inverted, averaged over the event's settled part, against the pre-contact
//      baseline) and the posterior over the body point and force that explain it
//      (contact_inference.h): provisional at detection, refined every
//      contact_load.refine_interval while the event is open (LocalisedEvent::history), final
//      when it ends.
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
// solve and the stored event allocate) or refines an open event's localisation
// (EstimatorOutput::refined); tested in tests/estimation/allocation_test.cc.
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
#include "estimation/contact_inference.h"
#include "estimation/contact_load.h"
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

// The covariance the contact inference weighs an event's contact load with (before its
// model-error inflation, ContactInferenceOptions::model_error). An event without a baseline
// (at the start of a log: ContactLoad::has_baseline false) keeps the posture's bias, so the
// non-noise part of the detector's covariance at its peak is added to kNoise and
// kNoiseAndModelError too:
enum class LocalisationCovariance {
  // The contact load's noise (ContactLoad::noise_cov: the plateau's and the baseline's).
  kNoise,
  // kNoise + 2 Sigma_model: the posture's bias at the two postures (the contact moves the
  // arm) as two independent draws.
  kNoiseAndModelError,
  // kNoise + Sigma(t_peak) - gamma W / 2: the non-noise part of the detector's predicted
  // covariance at the peak (GP variance, model error, motion term) added to the load's noise.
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
  bool localise = true;              // localise each event (provisional, refined, final)
  // The covariance of an event's contact load the inference starts from.
  LocalisationCovariance localisation_covariance = LocalisationCovariance::kNoise;
  // min_separation and ambiguity_chi2: the runner-up of LocalisedEvent::localisation and
  // LocalisedEvent::predicted (the other fields are those of ContactLocaliser::Localise).
  LocalisationOptions localisation;
  ContactLoadOptions contact_load;   // the plateau, the baseline, the refinement period
  ContactInferenceOptions inference;  // the force model, the grid, the credible level
  // Empty when valid for `model` (sizes of the GP and the covariance, ranges), else what is
  // wrong, naming the field.
  std::string Validate(const Model& model) const;
};

// One (provisional, refined or final) localisation of an event.
struct LocalisedForceSample {
  double t = 0.0;                 // [s] when it was made
  double t_from = 0.0, t_to = 0.0;  // [s] the plateau window it averaged
  int segment = 0;                // 0-based
  double s = 0.0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N] S_0
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // [m] S_0
  double set_width = 0.0;         // [segment lengths]
  int flags = 0;                  // AmbiguityFlag bits
  bool final = false;             // made when the event ended
};

// An event of the detector with its localisation (when EstimatorOptions::localise).
struct LocalisedEvent {
  ContactEvent event;
  bool localised = false;
  ContactLoad load;            // the settled contact load and its noise covariance
  ContactInference inference;  // the posterior over the body point, the credible set
  // inference's best point as a Localisation (best, ambiguous = inference.ambiguous(); the
  // candidates are each segment's best cell, the runner-up the best of those at least
  // localisation.min_separation away).
  Localisation localisation;
  // The covariance the inference used (EstimatorOptions::localisation_covariance) [N^2].
  Eigen::MatrixXd contact_cov;
  // The same solution scored under kPredicted's covariance (ContactLocaliser::Score).
  LocalisationScore predicted;
  // The provisional and refined localisations while the event was open, then the final one.
  std::vector<LocalisedForceSample> history;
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
  // The open event's localisation was made or refined at this sample (Estimator::open_history()).
  bool refined = false;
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
  // The open event's provisional and refined localisations so far (empty when none is open).
  const std::vector<LocalisedForceSample>& open_history() const { return open_history_; }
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
  // The contact load of the detector's event `index` (its peak so far when open).
  ContactLoad EventLoad(int index) const;
  // The covariance of an event's contact load of the given kind.
  Eigen::MatrixXd ContactCovariance(const ContactEvent& event, const ContactLoad& load,
                                    LocalisationCovariance kind) const;
  // Localises the open event (at detection, then every refine_interval); whether it did.
  bool RefineOpenEvent(double t);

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
  std::unique_ptr<ContactLoadTracker> load_;
  std::vector<LocalisedEvent> events_;
  std::vector<LocalisedForceSample> open_history_;
  int open_event_ = -1;        // the detector's event open_history_ belongs to
  double last_refine_ = 0.0;   // [s] of its last localisation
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

// The change test's event counts on a contact-free log (change_test.h's
// CalibrateChangeThreshold) through the estimator with `covariance`, counted after
// t[0] + settle [s]; CalibrateEstimatorCovariance calls it for the change method.
ChangeCalibration CalibrateChangeOnLog(const Model& model, const EstimatorOptions& options,
                                       const TauCovarianceModel& covariance, const Eigen::VectorXd& t,
                                       const Eigen::MatrixXd& q, const Eigen::MatrixXd& u, double settle);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_ESTIMATOR_H_
