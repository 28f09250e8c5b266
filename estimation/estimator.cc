#include "estimation/estimator.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "problems/errors.h"

namespace softdob {

const char* LocalisationCovarianceName(LocalisationCovariance c) {
  switch (c) {
    case LocalisationCovariance::kNoise: return "noise";
    case LocalisationCovariance::kNoiseAndModelError: return "model_error";
    case LocalisationCovariance::kPredicted: return "predicted";
  }
  return "";
}

const char* ObserverKindName(ObserverKind kind) {
  switch (kind) {
    case ObserverKind::kConstant: return "constant";
    case ObserverKind::kVariable: return "variable";
    case ObserverKind::kLearned: return "learned";
    case ObserverKind::kSchedule: return "schedule";
    case ObserverKind::kMomentum: return "momentum";
  }
  return "?";
}

ObserverKind ParseObserverKind(const std::string& name) {
  for (ObserverKind k : {ObserverKind::kConstant, ObserverKind::kVariable, ObserverKind::kLearned,
                         ObserverKind::kSchedule, ObserverKind::kMomentum}) {
    if (name == ObserverKindName(k)) return k;
  }
  throw InputError("", 0, "observer",
                   "expected constant, variable, learned, schedule or momentum, got '" + name + "'");
}

namespace {

std::string ValidateObserver(const EstimatorOptions& o, int nq, int nu) {
  std::string e;
  if (!(o.gamma0 > 0) || !std::isfinite(o.gamma0)) {
    return "gamma0: must be positive and finite, got " + std::to_string(o.gamma0);
  }
  if (o.observer == ObserverKind::kVariable &&
      !VariableGainParams{o.gamma0, o.pole, o.weight}.IsValid(&e)) {
    return "pole/weight: " + e;
  }
  if (o.observer == ObserverKind::kSchedule && !o.schedule.IsValid(&e)) return "schedule: " + e;
  if (!o.observer_options.IsValid(&e)) return "observer_options: " + e;
  if (o.observer == ObserverKind::kMomentum && !o.velocity_filter.IsValid(&e)) {
    return "velocity_filter: " + e;
  }
  const bool wants_gp = o.observer == ObserverKind::kLearned;
  const bool takes_gp =
      wants_gp || o.observer == ObserverKind::kSchedule || o.observer == ObserverKind::kMomentum;
  if (wants_gp && !o.gp) return "gp: the learned observer needs a GP of Psi_hat";
  if (o.gp && !takes_gp) {
    return std::string("gp: a GP correction needs the learned, schedule or momentum observer, not ") +
           ObserverKindName(o.observer);
  }
  if (o.gp) {
    if (!o.gp_inputs.IsValid(&e)) return "gp_inputs: " + e;
    if (o.gp->input_dim() != o.gp_inputs.InputDim(nq, nu)) {
      return "gp: input dimension " + std::to_string(o.gp->input_dim()) + ", expected " +
             std::to_string(o.gp_inputs.InputDim(nq, nu)) + " for gp_input " +
             GpInputName(o.gp_inputs.input);
    }
    if (o.gp->output_dim() != nq) {
      return "gp: output dimension " + std::to_string(o.gp->output_dim()) + ", expected nq = " +
             std::to_string(nq);
    }
  }
  return "";
}

std::string ValidateMapAndDetection(const EstimatorOptions& o, const Model& model) {
  std::string e;
  if (!o.map.IsValid(&e)) return "map: " + e;
  for (size_t i = 0; i < o.points.size(); ++i) {
    const BodyPoint& p = o.points[i];
    if (p.segment < 0 || p.segment >= model.num_segments() || !(p.s >= 0.0 && p.s <= 1.0)) {
      return "points[" + std::to_string(i) + "]: segment " + std::to_string(p.segment) +
             " (0-based, < " + std::to_string(model.num_segments()) + "), s " +
             std::to_string(p.s) + " (in [0, 1])";
    }
  }
  if (!o.covariance) return "";
  if (o.covariance->nq() != model.nq()) {
    return "covariance: " + std::to_string(o.covariance->nq()) + " coordinates, the model has " +
           std::to_string(model.nq());
  }
  if (!o.covariance->IsValid(&e)) return "covariance: " + e;
  if (!o.detector.IsValid(&e)) return "detector: " + e;
  if (o.localise && !o.localisation.IsValid(&e)) return "localisation: " + e;
  if (o.localise && !o.contact_load.IsValid(&e)) return "contact_load: " + e;
  if (o.localise && !o.inference.IsValid(&e)) return "inference: " + e;
  return "";
}

std::vector<BodyPoint> ResolvePoints(const EstimatorOptions& o, const Model& model) {
  if (!o.points.empty()) return o.points;
  std::vector<BodyPoint> tips(model.num_segments());
  for (int i = 0; i < model.num_segments(); ++i) tips[i] = {i, 1.0};
  return tips;
}

}  // namespace

std::string EstimatorOptions::Validate(const Model& model) const {
  if (const std::string e = ValidateModel(model); !e.empty()) return "model: " + e;
  if (std::string e = ValidateObserver(*this, model.nq(), model.nu()); !e.empty()) return e;
  return ValidateMapAndDetection(*this, model);
}

std::unique_ptr<DisturbanceObserver> MakeEstimatorObserver(
    const Model& model, const EstimatorOptions& o, std::shared_ptr<GpCorrection>* correction) {
  CHECK(correction != nullptr);
  correction->reset();
  const int nq = model.nq(), nu = model.nu();
  switch (o.observer) {
    case ObserverKind::kSchedule: {
      auto obs = MakeScheduleObserver(model, o.schedule, o.observer_options);
      if (o.gp) {  // the tuned schedule with the learned correction of eq. (14)
        *correction = std::make_shared<GpCorrection>(o.gp, nq, nu, o.gp_inputs);
        obs->SetModelCorrection(*correction);
      }
      return obs;
    }
    case ObserverKind::kLearned:
      *correction = std::make_shared<GpCorrection>(o.gp, nq, nu, o.gp_inputs);
      return MakeLearnedConstantGainObserver(model, o.gamma0, *correction, o.observer_options);
    case ObserverKind::kConstant:
      return MakeConstantGainObserver(model, o.gamma0, o.observer_options);
    case ObserverKind::kVariable:
      return MakeVariableGainObserver(model, {o.gamma0, o.pole, o.weight}, o.observer_options);
    case ObserverKind::kMomentum:
      break;
  }
  LOG(FATAL) << "MakeEstimatorObserver: " << ObserverKindName(o.observer)
             << " is made by MakeEstimatorMomentumObserver";
  return nullptr;
}

std::unique_ptr<MomentumObserver> MakeEstimatorMomentumObserver(
    const Model& model, const EstimatorOptions& o, std::shared_ptr<GpCorrection>* correction) {
  CHECK(correction != nullptr);
  CHECK(o.observer == ObserverKind::kMomentum);
  correction->reset();
  MomentumObserverOptions mo;
  mo.velocity_filter = o.velocity_filter;
  auto obs = std::make_unique<MomentumObserver>(model, o.gamma0, mo);
  if (o.gp) {
    *correction = std::make_shared<GpCorrection>(o.gp, model.nq(), model.nu(), o.gp_inputs);
    obs->SetModelCorrection(*correction);
  }
  return obs;
}

CovarianceCalibration CalibrateEstimatorCovariance(
    const Model& model, const EstimatorOptions& options, const Eigen::VectorXd& t,
    const Eigen::MatrixXd& q, const Eigen::MatrixXd& u,
    const CovarianceCalibrationOptions& calibration, int64_t* rejected) {
  if (std::string e = options.Validate(model); !e.empty()) throw InputError("", 0, "options", e);
  CHECK_EQ(q.rows(), t.size());
  CHECK_EQ(u.rows(), t.size());
  // The same observer as the estimator's (without covariance: nothing to detect yet).
  EstimatorOptions bare = options;
  bare.covariance.reset();
  bare.points = {BodyPoint{0, 1.0}};
  Estimator est(model, bare);
  Eigen::MatrixXd tau_hat(t.size(), model.nq());
  // The motion features along the run (accepted samples; a rejected one repeats the last).
  const bool fit_motion = calibration.motion_term;
  Eigen::MatrixXd motion(fit_motion ? t.size() : 0, fit_motion ? 2 : 0);
  MotionFeatures features(model.nq(), options.velocity_filter);
  double gamma_sum = 0.0;
  int64_t gamma_n = 0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const EstimatorOutput& out = est.Update(t[k], q.row(k).transpose(), u.row(k).transpose());
    tau_hat.row(k) = out.estimate->tau_hat.transpose();
    if (out.status == UpdateStatus::kOk) {
      gamma_sum += out.estimate->gamma;
      ++gamma_n;
      if (fit_motion) features.Update(t[k], q.row(k).transpose(), out.estimate->gamma);
    }
    if (fit_motion) motion.row(k) = features.features().transpose();
  }
  if (rejected) *rejected = est.rejected_samples();
  if (gamma_n == 0) throw InputError("", 0, "calibration log", "the observer accepted no sample");
  // The GP's predictive variance along the run (a GP-corrected observer), per sample.
  const bool has_gp = options.gp != nullptr;
  Eigen::MatrixXd gp_var(t.size(), has_gp ? model.nq() : 0);
  if (has_gp) {
    GpCorrection corr(options.gp, model.nq(), model.nu(), options.gp_inputs);
    Eigen::VectorXd mean, var;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      corr.CalcWithVariance(q.row(k).transpose(), u.row(k).transpose(), &mean, &var);
      gp_var.row(k) = var.transpose();
    }
  }
  // The noise term is gamma W / 2 at the calibration run's mean gain.
  CovarianceCalibration c =
      CalibrateTauCovariance(t, u, tau_hat, gp_var, gamma_sum / gamma_n, calibration, motion);
  c.model.motion_filter = options.velocity_filter;
  if (options.detector.method == DetectionMethod::kChange) {
    const double settle = calibration.settle_time > 0.0 ? calibration.settle_time : 5.0 / (gamma_sum / gamma_n);
    c.model.change = CalibrateChangeOnLog(model, options, c.model, t, q, u, settle);
  }
  return c;
}

ChangeCalibration CalibrateChangeOnLog(const Model& model, const EstimatorOptions& options,
                                       const TauCovarianceModel& covariance, const Eigen::VectorXd& t,
                                       const Eigen::MatrixXd& q, const Eigen::MatrixXd& u, double settle) {
  EstimatorOptions o = options;
  o.covariance = covariance;
  o.localise = false;
  o.points = {BodyPoint{0, 1.0}};
  Estimator est(model, o);
  DetectorTrace trace;
  trace.noise_intensity = covariance.noise_intensity;
  trace.q.resize(t.size(), model.nq());
  trace.u.resize(t.size(), model.nu());
  trace.tau_hat.resize(t.size(), model.nq());
  Eigen::Index n = 0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const EstimatorOutput& out = est.Update(t[k], q.row(k).transpose(), u.row(k).transpose());
    if (out.status != UpdateStatus::kOk) continue;
    trace.t.push_back(t[k]);
    trace.gamma.push_back(out.estimate->gamma);
    trace.q.row(n) = q.row(k);
    trace.u.row(n) = u.row(k);
    trace.tau_hat.row(n) = out.estimate->tau_hat.transpose();
    trace.cov.push_back(out.tau_cov);
    ++n;
  }
  trace.q.conservativeResize(n, Eigen::NoChange);
  trace.u.conservativeResize(n, Eigen::NoChange);
  trace.tau_hat.conservativeResize(n, Eigen::NoChange);
  if (n == 0) throw InputError("", 0, "calibration log", "the observer accepted no sample");
  return CalibrateChangeThreshold(trace, options.detector, trace.t.front() + settle);
}

Estimator::Estimator(const Model& model, const EstimatorOptions& options)
    : model_(model), options_(options), mapper_(model, options.map) {
  if (std::string e = options_.Validate(model_); !e.empty()) {
    throw InputError("", 0, "estimator options", e);
  }
  points_ = ResolvePoints(options_, model_);
  if (options_.observer == ObserverKind::kMomentum) {
    momentum_ = MakeEstimatorMomentumObserver(model_, options_, &gp_correction_);
    // Sized before the first accepted sample (a rejected first sample reports it).
    momentum_estimate_.tau_hat.setZero(model_.nq());
    momentum_estimate_.qhat.setZero(model_.nq());
    momentum_estimate_.qhat_dot.setZero(model_.nq());
    momentum_estimate_.gamma = options_.gamma0;
  } else {
    observer_ = MakeEstimatorObserver(model_, options_, &gp_correction_);
  }
  const int nq = model_.nq();
  out_.forces.resize(points_.size());
  if (options_.covariance) {
    predictor_ = std::make_unique<TauCovariancePredictor>(*options_.covariance, gp_correction_);
    if (options_.covariance->has_motion_term()) {
      motion_ = std::make_unique<MotionFeatures>(nq, options_.covariance->motion_filter);
    }
    DetectorOptions d = options_.detector;
    d.inputs = model_.nu();
    detector_ = std::make_unique<ContactDetector>(nq, d);
    if (options_.localise) {
      localiser_ = std::make_unique<ContactLocaliser>(model_, options_.localisation);
      load_ = std::make_unique<ContactLoadTracker>(nq, options_.contact_load);
      open_history_.reserve(64);
    }
    out_.has_covariance = true;
    out_.tau_cov.setZero(nq, nq);
    noise_cov_.setZero(nq, nq);
    out_.force_cov.assign(points_.size(), Eigen::Matrix3d::Zero());
  }
}

Estimator::~Estimator() = default;

std::string Estimator::DescribeObserver() const {
  if (observer_) {
    // The gain of eq. (11), (12) or (3); with the GP, eq. (14)'s correction on that gain.
    const std::string gain = observer_->gain().Describe();
    if (!gp_correction_) return gain;
    const std::string input = GpInputName(options_.gp_inputs.input);
    return (options_.observer == ObserverKind::kLearned ? "learned (eq. 14): " : "") + gain +
           " + Psi_hat (GP correction on " + input + ")";
  }
  const FilteredDerivativeOptions& f = options_.velocity_filter;
  return "momentum observer on model (1), gamma = " + std::to_string(options_.gamma0) +
         " 1/s, qd from a filtered derivative of q (bandwidth " + std::to_string(f.bandwidth) +
         " rad/s, zeta " + std::to_string(f.zeta) + ", delay " + std::to_string(f.GroupDelay()) +
         " s)" + (gp_correction_ ? " + Psi_hat (GP correction on " +
                                     std::string(GpInputName(options_.gp_inputs.input)) + ")"
                               : "");
}

UpdateStatus Estimator::StepObserver(double t, const Eigen::VectorXd& q,
                                     const Eigen::VectorXd& u) {
  if (observer_) {
    return (first_ || !observer_->is_reset()) ? observer_->Reset(t, q, u)
                                              : observer_->Update(t, q, u);
  }
  const UpdateStatus st = (first_ || !momentum_->is_reset()) ? momentum_->Reset(t, q, u)
                                                              : momentum_->Update(t, q, u);
  if (st == UpdateStatus::kOk) {
    Estimate& e = momentum_estimate_;
    e.t = t;
    e.tau_hat = momentum_->tau_hat();
    e.qhat = q;  // no model state: the observer integrates the measured posture's momentum
    e.qhat_dot = momentum_->velocity_filter().qd();
    e.gamma = e.step_gain = momentum_->gamma();
    e.gamma_dot = 0.0;
    e.correction = 1.0;
  }
  return st;
}

const Estimate& Estimator::CurrentEstimate() const {
  return observer_ ? observer_->estimate() : momentum_estimate_;
}

void Estimator::Reset() {
  first_ = true;
  rejected_ = samples_ = 0;
  events_.clear();
  open_history_.clear();
  open_event_ = -1;
  if (load_) load_->Reset();
  if (detector_) detector_->Reset();
  if (motion_) motion_->Reset();
  out_.status = UpdateStatus::kNotReset;
  out_.estimate = nullptr;
  out_.detection = {};
  out_.closed_event = -1;
  out_.refined = false;
}

void Estimator::MapForces(const Eigen::VectorXd& q, const Estimate& e) {
  if (options_.points.empty()) {
    mapper_.MapTips(q, e.tau_hat, &out_.forces);
  } else {
    for (size_t i = 0; i < points_.size(); ++i) {
      out_.forces[i] = mapper_.Map(q, e.tau_hat, points_[i].segment, points_[i].s);
    }
  }
}

void Estimator::PredictCovariance(const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                                  const Estimate& e) {
  if (motion_) {
    predictor_->Calc(q, u, e.gamma, motion_->Update(e.t, q, e.gamma), &out_.tau_cov);
  } else {
    predictor_->Calc(q, u, e.gamma, &out_.tau_cov);
  }
  for (size_t i = 0; i < points_.size(); ++i) {
    out_.force_cov[i] =
        CalcForceCovariance(&mapper_, q, points_[i].segment, points_[i].s, out_.tau_cov, &force_ws_);
  }
}

Eigen::MatrixXd Estimator::ContactCovariance(const ContactEvent& event, const ContactLoad& load,
                                             LocalisationCovariance kind) const {
  const TauCovarianceModel& m = *options_.covariance;
  // The non-noise part of the detector's covariance at the peak: the posture's bias (GP
  // variance, model error, motion term).
  const Eigen::MatrixXd bias = event.peak_cov - 0.5 * m.gamma * m.noise_intensity;
  Eigen::MatrixXd cov = load.noise_cov;
  switch (kind) {
    case LocalisationCovariance::kNoise:
      break;
    case LocalisationCovariance::kNoiseAndModelError:
      // The posture's bias differs between the baseline's posture and the plateau's (the
      // contact moved the arm): two independent draws of Sigma_model at most.
      cov += 2.0 * m.model_error;
      break;
    case LocalisationCovariance::kPredicted:
      return cov + bias;
  }
  // Without a baseline (an event at the start of a log) the bias is not cancelled.
  if (!load.has_baseline) cov += bias;
  return cov;
}

namespace {

LocalisedForceSample HistoryRow(double t, const ContactLoad& load, const ContactInference& inf,
                                bool final) {
  LocalisedForceSample r;
  r.t = t;
  r.t_from = load.t_from;
  r.t_to = load.t_to;
  r.segment = inf.best.segment;
  r.s = inf.best.s;
  r.force = inf.best.force;
  r.point = inf.best.point;
  r.set_width = inf.set_width;
  r.flags = inf.flags;
  r.final = final;
  return r;
}

}  // namespace

ContactLoad Estimator::EventLoad(int index) const {
  const std::vector<ContactEvent>& detected = detector_->events();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double not_before = index > 0 ? detected[index - 1].t_end : -std::numeric_limits<double>::infinity();
  return load_->Load(detected[index].t_start, detected[index].t_hold_end, not_before,
                     options_.covariance->noise_intensity, index > 0 ? detected[index - 1].t_hold_end : nan);
}

bool Estimator::RefineOpenEvent(double t) {
  const std::vector<ContactEvent>& detected = detector_->events();
  if (detected.empty() || !detected.back().open) return false;
  const int index = static_cast<int>(detected.size()) - 1;
  if (index != open_event_) {
    open_event_ = index;
    open_history_.clear();
  } else if (t - last_refine_ < options_.contact_load.refine_interval) {
    return false;
  }
  last_refine_ = t;
  const ContactLoad load = EventLoad(index);
  if (!load.valid) return false;
  const Eigen::MatrixXd cov =
      ContactCovariance(detected.back(), load, options_.localisation_covariance);
  const ContactInference inf = InferContact(model_, load.q, load.tau, cov, options_.inference);
  open_history_.push_back(HistoryRow(t, load, inf, false));
  return true;
}

// Localises every event the detector has closed since the last call (a split closes one
// and opens the next at the same sample); returns the index of the last one, or -1.
int Estimator::CollectClosedEvents() {
  const std::vector<ContactEvent>& detected = detector_->events();
  int closed = -1;
  while (events_.size() < detected.size() && !detected[events_.size()].open) {
    const int index = static_cast<int>(events_.size());
    LocalisedEvent le;
    le.event = detected[index];
    if (localiser_) {
      le.load = EventLoad(index);
      if (le.load.valid) {
        le.contact_cov = ContactCovariance(le.event, le.load, options_.localisation_covariance);
        le.inference = InferContact(model_, le.load.q, le.load.tau, le.contact_cov, options_.inference);
        le.localisation = AsLocalisation(le.inference, options_.localisation.min_separation);
        le.predicted = localiser_->Score(
            le.load.q, le.load.tau, le.localisation,
            ContactCovariance(le.event, le.load, LocalisationCovariance::kPredicted));
        le.localised = true;
        if (index == open_event_) le.history = open_history_;
        le.history.push_back(HistoryRow(le.event.t_end, le.load, le.inference, true));
      }
      if (index == open_event_) {
        open_history_.clear();
        open_event_ = -1;
      }
    }
    events_.push_back(std::move(le));
    closed = static_cast<int>(events_.size()) - 1;
  }
  return closed;
}

const EstimatorOutput& Estimator::Update(double t, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& u) {
  CHECK_EQ(q.size(), model_.nq());
  CHECK_EQ(u.size(), model_.nu());
  const UpdateStatus st = StepObserver(t, q, u);
  first_ = false;
  ++samples_;
  if (st != UpdateStatus::kOk) ++rejected_;
  const Estimate& e = CurrentEstimate();
  out_.t = t;
  out_.status = st;
  out_.estimate = &e;
  out_.closed_event = -1;
  out_.refined = false;
  // A rejected sample (non-finite, non-increasing t, ...) holds every output: the map, the
  // covariance and the detector see only accepted samples.
  if (st != UpdateStatus::kOk) return out_;
  MapForces(q, e);
  if (detector_) {
    PredictCovariance(q, u, e);
    noise_cov_.noalias() = (0.5 * e.gamma) * options_.covariance->noise_intensity;
    out_.detection = detector_->Update(t, q, u, e.tau_hat, out_.tau_cov, noise_cov_, e.gamma);
    if (load_) load_->Push(t, q, e.tau_hat, e.gamma);
    out_.closed_event = CollectClosedEvents();
    if (load_ && options_.localise) out_.refined = RefineOpenEvent(t);
  }
  return out_;
}

int Estimator::Finish() {
  if (!detector_) return -1;
  detector_->Finish();
  return CollectClosedEvents();
}

}  // namespace softdob
