#include "estimation/estimator_settings.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>
#include <utility>

#include "estimation/change_test.h"
#include "estimation/estimator_io.h"
#include "estimation/gains_io.h"
#include "estimation/input_scales.h"
#include "learning/errors.h"
#include "learning/gp_io.h"
#include "problems/errors.h"
#include "problems/internal/tool_main.h"

namespace softdob {
namespace {

template <typename T>
T ParseChoice(const std::string& flag, const std::string& value,
              const std::vector<std::pair<std::string, T>>& choices) {
  std::string names;
  for (const auto& [name, v] : choices) {
    if (value == name) return v;
    names += (names.empty() ? "" : " or ") + name;
  }
  throw InputError("", 0, flag, "expected " + names + ", got '" + value + "'");
}

using S = EstimatorSettings;

// The localiser's options and covariance from the localise_* settings.
void SetLocalisation(const EstimatorSettings& s, EstimatorOptions* o) {
  o->localisation_covariance = ParseChoice<LocalisationCovariance>(
      "--localise_covariance", s.localise_covariance,
      {{"predicted", LocalisationCovariance::kPredicted},
       {"noise", LocalisationCovariance::kNoise},
       {"model_error", LocalisationCovariance::kNoiseAndModelError}});
  if (s.localise_with_model_error) {
    if (s.given.count("localise_covariance") &&
        o->localisation_covariance != LocalisationCovariance::kNoiseAndModelError) {
      throw InputError("", 0, "--localise_with_model_error",
                       "contradicts --localise_covariance=" + s.localise_covariance);
    }
    o->localisation_covariance = LocalisationCovariance::kNoiseAndModelError;
  }
  LocalisationOptions& L = o->localisation;
  L.ambiguity_chi2 = s.localise_ambiguity_chi2;
  L.min_separation = s.localise_min_separation;
  ContactInferenceOptions& I = o->inference;
  I.cells = s.localise_cells;
  I.level = s.localise_level;
  I.friction = s.localise_friction;
  I.free_force = s.localise_free_force;
  I.model_error = s.localise_model_error;
  I.max_width = s.localise_max_width;
  I.max_force_spread = s.localise_max_force_spread;
  o->contact_load.settle_fraction = s.localise_settle_fraction;
  o->contact_load.refine_interval = s.localise_refine_interval;
  if (std::string e; !I.IsValid(&e)) throw InputError("", 0, "--localise_*", e);
  if (std::string e; !o->contact_load.IsValid(&e)) throw InputError("", 0, "--localise_*", e);
  if (std::string e; !L.IsValid(&e)) throw InputError("", 0, "--localise_*", e);
}

// The observer kind and its files (GP, gains) from the settings.
void SetObserverKind(const EstimatorSettings& s, EstimatorOptions* o) {
  o->observer = ParseChoice<ObserverKind>("--observer", s.observer,
                                          {{"constant", ObserverKind::kConstant},
                                           {"variable", ObserverKind::kVariable},
                                           {"learned", ObserverKind::kLearned},
                                           {"momentum", ObserverKind::kMomentum}});
  if (o->observer == ObserverKind::kLearned && s.gp.empty()) {
    throw InputError("", 0, "--gp", "--observer=learned needs a GP file (--gp=FILE)");
  }
  if (!s.gp.empty() && s.gains.empty() && o->observer != ObserverKind::kLearned &&
      o->observer != ObserverKind::kMomentum) {
    throw InputError("", 0, "--gp", "a GP file needs --observer=learned, --observer=momentum or --gains");
  }
  if (!s.gains.empty() && o->observer == ObserverKind::kMomentum) {
    throw InputError("", 0, "--gains", "a gains file is for the observers of eq. (3), not --observer=momentum");
  }
  if (!s.gains.empty()) {
    o->observer = ObserverKind::kSchedule;
    o->schedule = ReadGainsFile(s.gains);
  }
}

// The GP file: its model and its input record (which sets gp_input and gp_u_scale unless
// they are given; a given one that differs is refused).
void LoadGpOfSettings(const EstimatorSettings& s, const Model& model, EstimatorOptions* o,
                      std::vector<std::string>* warnings) {
  learning::GpInputRecord record;
  try {
    o->gp = std::make_shared<learning::MultiOutputGp>(learning::LoadGp(s.gp, -1, model.nq(), &record));
  } catch (const learning::DataError& e) {
    throw InputError(s.gp, 0, "--gp", e.what());
  }
  ApplyGpInputRecord(record, s.gp, model.nq(), model.nu(), s.given.count("gp_input") > 0,
                     s.gp_u_scale > 0.0, &o->gp_inputs);
  if (!record.recorded() && warnings) {
    std::ostringstream w;
    w << s.gp << ": no input record (a file from before issue 19): using --gp_input="
      << GpInputName(o->gp_inputs.input) << " and --gp_u_scale=" << o->gp_inputs.u_scale;
    warnings->push_back(w.str());
  }
  const int p = o->gp_inputs.InputDim(model.nq(), model.nu());
  if (o->gp->input_dim() != p) {
    throw InputError(s.gp, 0, "input_dim",
                     "model saved for input dimension " + std::to_string(o->gp->input_dim()) +
                         ", expected " + std::to_string(p) + " for --gp_input=" + GpInputName(o->gp_inputs.input));
  }
}

}  // namespace

const std::vector<EstimatorSettingField>& EstimatorSettingFields() {
  static const std::vector<EstimatorSettingField> fields = {
      {"observer", &S::observer},
      {"gp", &S::gp},
      {"gp_input", &S::gp_input},
      {"gp_u_scale", &S::gp_u_scale},
      {"gp_gate", &S::gp_gate},
      {"gp_gate_lower", &S::gp_gate_lower},
      {"gp_gate_upper", &S::gp_gate_upper},
      {"gains", &S::gains},
      {"gamma0", &S::gamma0},
      {"p", &S::p},
      {"weight", &S::weight},
      {"velocity_bandwidth", &S::velocity_bandwidth},
      {"velocity_zeta", &S::velocity_zeta},
      {"hold", &S::hold},
      {"max_gap", &S::max_gap},
      {"point", &S::point},
      {"pinv", &S::pinv},
      {"pinv_tol", &S::pinv_tol},
      {"pinv_damping", &S::pinv_damping},
      {"detector", &S::detector},
      {"false_event_rate", &S::false_event_rate},
      {"change_threshold", &S::change_threshold},
      {"release_threshold", &S::release_threshold},
      {"false_alarm_rate", &S::false_alarm_rate},
      {"release_rate", &S::release_rate},
      {"min_duration", &S::min_duration},
      {"min_off_duration", &S::min_off_duration},
      {"calibration_settle", &S::calibration_settle},
      {"calibration_motion", &S::calibration_motion},
      {"calibration_u_tolerance", &S::calibration_u_tolerance},
      {"calibration_min_window", &S::calibration_min_window},
      {"localise", &S::localise},
      {"localise_covariance", &S::localise_covariance},
      {"localise_with_model_error", &S::localise_with_model_error},
      {"localise_ambiguity_chi2", &S::localise_ambiguity_chi2},
      {"localise_min_separation", &S::localise_min_separation},
      {"localise_cells", &S::localise_cells},
      {"localise_level", &S::localise_level},
      {"localise_friction", &S::localise_friction},
      {"localise_free_force", &S::localise_free_force},
      {"localise_model_error", &S::localise_model_error},
      {"localise_max_width", &S::localise_max_width},
      {"localise_max_force_spread", &S::localise_max_force_spread},
      {"localise_settle_fraction", &S::localise_settle_fraction},
      {"localise_refine_interval", &S::localise_refine_interval},
  };
  return fields;
}

const EstimatorSettingField* FindEstimatorSetting(const std::string& name) {
  for (const EstimatorSettingField& f : EstimatorSettingFields()) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

EstimatorOptions EstimatorOptionsFromSettings(const EstimatorSettings& s, const Model& model,
                                              std::vector<std::string>* warnings) {
  EstimatorOptions o;
  SetObserverKind(s, &o);
  o.gamma0 = s.gamma0;
  o.pole = s.p;
  o.velocity_filter = {s.velocity_bandwidth, s.velocity_zeta};
  o.weight = s.weight;
  o.gp_inputs.input = ParseGpInput(s.gp_input);
  if (!(s.gp_u_scale >= 0.0)) throw InputError("", 0, "--gp_u_scale", "must be >= 0 (0: gp.yaml's)");
  o.gp_inputs.u_scale = s.gp_u_scale > 0.0 ? s.gp_u_scale : 1e-5;  // 1e-5: pre-issue-19 files
  o.gp_inputs.gate = s.gp_gate;
  o.gp_inputs.gate_lower = s.gp_gate_lower;
  o.gp_inputs.gate_upper = s.gp_gate_upper;
  o.observer_options.hold = ParseChoice<SampleHold>(
      "--hold", s.hold, {{"foh", SampleHold::kFirstOrder}, {"zoh", SampleHold::kZeroOrder}});
  o.map.method = ParseChoice<CartesianMapOptions::Method>(
      "--pinv", s.pinv, {{"truncated", CartesianMapOptions::Method::kTruncated},
                         {"damped", CartesianMapOptions::Method::kDamped}});
  o.map.rel_tol = s.pinv_tol;
  o.map.damping = s.pinv_damping;
  o.detector.method = ParseChoice<DetectionMethod>(
      "--detector", s.detector, {{"change", DetectionMethod::kChange}, {"threshold", DetectionMethod::kThreshold}});
  o.detector.false_event_rate = s.false_event_rate;
  o.detector.change_threshold = s.change_threshold;
  o.detector.release_threshold = s.release_threshold;
  o.detector.false_alarm_rate = s.false_alarm_rate;
  o.detector.release_rate = s.release_rate;
  o.detector.min_duration = s.min_duration;
  o.detector.min_off_duration = s.min_off_duration;
  o.localise = s.localise;
  SetLocalisation(s, &o);
  o.points = ParseBodyPoints(s.point, model.num_segments(), "--point");
  if (!s.gp.empty()) LoadGpOfSettings(s, model, &o, warnings);
  if (std::string e = o.Validate(model); !e.empty()) throw InputError("", 0, "flags", e);
  return o;
}

std::string ApplyChangeCalibration(const EstimatorSettings& s, EstimatorOptions* o,
                                   std::vector<std::string>* warnings) {
  CHECK(warnings != nullptr);
  if (o->detector.method != DetectionMethod::kChange || !o->covariance) return "";
  char text[320];
  const ChangeCalibration& c = o->covariance->change;
  if (!c.empty()) {
    o->detector.white_noise = c.white_noise;
    o->detector.load_model = c.load_model;
  }
  if (s.change_threshold > 0.0) {
    std::snprintf(text, sizeof(text), "given: %.4g (--change_threshold)", s.change_threshold);
    return text;
  }
  if (c.empty() || !c.Matches(o->detector)) {
    o->detector.white_noise.resize(0);
    o->detector.load_model.resize(0, 0);
    warnings->push_back(std::string(c.empty() ? "the covariance has no change-test calibration"
                                              : "the covariance's change-test calibration was counted with other "
                                                "test settings") +
                        ": the onset threshold is the union bound for white noise, which motion will exceed; "
                        "calibrate on a contact-free log with motion (--calibration_log)");
    return "union bound (no calibration)";
  }
  bool extrapolated = false;
  // Never below the union bound: a quiet calibration would otherwise set a threshold that
  // only its own noise respects.
  const double floor = UnionBoundThreshold(o->detector, static_cast<int>(c.white_noise.size()));
  auto [rest, motion] = c.ThresholdFor(s.false_event_rate, &extrapolated);
  rest = std::max(rest, floor);
  motion = std::max(motion, floor);
  o->detector.change_threshold = rest;
  o->detector.change_threshold_motion = motion;
  std::snprintf(text, sizeof(text),
                "%.4g at rest, %.4g in motion for %.3g events/min, %s %.3g min at rest and %.3g min in motion of "
                "contact-free calibration",
                rest, motion, s.false_event_rate,
                extrapolated ? "extrapolated from the event counts' tail over" : "counted over", c.minutes,
                c.motion_minutes);
  return text;
}

MotionLog ReadEstimatorLog(const std::string& path, const Model& model, const EstimatorSettings& s) {
  MotionLogOptions lo;
  lo.max_gap = s.max_gap;
  lo.model_name = model.name;
  return ReadMotionLog(path, model.nq(), model.nu(), lo);
}

CovarianceCalibration CalibrateCovarianceFromLog(const Model& model, const EstimatorOptions& options,
                                                 const MotionLog& log, const EstimatorSettings& s,
                                                 std::vector<std::string>* warnings) {
  CHECK(warnings != nullptr);
  CovarianceCalibrationOptions co;
  co.settle_time = co.hold_settle_time = s.calibration_settle;
  co.min_window = s.calibration_min_window;
  co.motion_term = s.calibration_motion;
  const InputScale u_scale = CalcInputScale(log.u);
  co.u_tolerance = ResolveHoldTolerance(s.calibration_u_tolerance, u_scale, "--calibration_u_tolerance");
  if (std::string e; !co.IsValid(&e)) throw InputError("", 0, "--calibration_*", e);
  const std::string merged =
      HoldToleranceWarning(co.u_tolerance, u_scale, log.path() + ": --calibration_u_tolerance");
  if (!merged.empty()) warnings->push_back(merged);
  CovarianceCalibration c;
  int64_t rejected = 0;
  try {
    c = CalibrateEstimatorCovariance(model, options, log.t, log.q, log.u, co, &rejected);
  } catch (const InputError& e) {
    throw InputError(log.path(), 0, "--calibration_log", e.what());
  }
  if (rejected > 0) {
    warnings->push_back(log.path() + ": " + std::to_string(rejected) +
                        " samples rejected by the observer (estimate held)");
  }
  if (const std::string w = CalibrationHoldWarning(c); !w.empty()) warnings->push_back(log.path() + ": " + w);
  if (std::string e; !c.model.IsValid(&e)) {
    throw InputError(log.path(), 0, "--calibration_log",
                     "the calibrated covariance is unusable (" + e + "): is the log noise-free or too short?");
  }
  return c;
}

}  // namespace softdob
