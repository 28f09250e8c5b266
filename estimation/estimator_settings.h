#ifndef SOFTDOB_ESTIMATION_ESTIMATOR_SETTINGS_H_
#define SOFTDOB_ESTIMATION_ESTIMATOR_SETTINGS_H_

// The estimator's settings by name (issue 23): the values softdob_estimate takes as flags
// and the Python module (python/) as keyword arguments, with the same names, defaults and
// checks, so that a Python run and a CLI run given the same settings build the same
// EstimatorOptions (estimator.h) and the same covariance calibration.
//
//   softdob::EstimatorSettings s;          // softdob_estimate's defaults
//   s.observer = "learned"; s.gamma0 = 0.5; s.gp = "psi/gp.yaml"; s.point = "3:1";
//   s.given.insert("gp_input");            // a setting given by the user (see `given`)
//   softdob::EstimatorOptions o = softdob::EstimatorOptionsFromSettings(s, model);
//   softdob::CovarianceCalibration c = softdob::CalibrateCovarianceFromLog(model, o, cal, s, &warnings);
//
// Errors are InputError naming the flag ("--gamma0", ...) and the file where one is read.

#include <set>
#include <string>
#include <variant>
#include <vector>

#include "estimation/estimate_covariance.h"
#include "estimation/estimator.h"
#include "problems/motion_log.h"

namespace softdob {

struct EstimatorSettings {
  // The observer (softdob_estimate --help says what each means).
  std::string observer = "constant";  // constant, variable, learned, momentum
  std::string gp;                     // GP file of Psi_hat (gp.yaml), or ""
  std::string gp_input = "q";         // q, qu, u; by default the one gp.yaml records
  double gp_u_scale = 0.0;            // 0: gp.yaml's
  bool gp_gate = true;
  double gp_gate_lower = 0.05;
  double gp_gate_upper = 0.5;
  std::string gains;                  // gains file of eq. (3), or ""
  double gamma0 = 10.0;               // [1/s]
  double p = 10.0;                    // [1/s]
  double weight = 10.0;               // [s^2/m]
  double velocity_bandwidth = 50.0;   // [rad/s]
  double velocity_zeta = 1.0;
  std::string hold = "foh";           // foh or zoh
  double max_gap = 1.0;               // [s] of the logs read; 0: no limit
  // The Cartesian map.
  std::string point;                  // "", "all" or SEG:S[,SEG:S..]
  std::string pinv = "truncated";     // truncated or damped
  double pinv_tol = 1e-2;
  double pinv_damping = 1e-3;
  // Detection.
  std::string detector = "change";    // change (change_test.h) or threshold
  double false_event_rate = 1.0;      // [1/min] of contact-free motion (change)
  double change_threshold = 0.0;      // the onset threshold itself; 0: from the calibration
  double release_threshold = 7.0;     // the release CUSUM's threshold (change)
  double false_alarm_rate = 0.01;
  double release_rate = 0.5;
  double min_duration = 0.2;          // [s]
  double min_off_duration = 0.5;      // [s]
  // Covariance calibration (CalibrateCovarianceFromLog).
  double calibration_settle = -1.0;   // [s]; <= 0: 5 / gamma
  bool calibration_motion = true;
  double calibration_u_tolerance = 0.0;  // in u's unit; 0: from the log
  double calibration_min_window = -1.0;  // [s]; <= 0: 4 / gamma
  // Localisation.
  bool localise = true;
  std::string localise_covariance = "noise";  // noise, predicted, model_error
  bool localise_with_model_error = false;
  double localise_ambiguity_chi2 = 1.0;
  double localise_min_separation = 0.25;
  int localise_cells = 40;                 // grid cells per segment
  double localise_level = 0.9;             // credible level
  double localise_friction = 0.3;          // tangential prior sd / normal force
  bool localise_free_force = false;        // a free 3-D force
  double localise_model_error = 0.0;       // kappa (summary.json's contact_calibration)
  double localise_max_width = 0.25;        // [segment lengths]
  double localise_max_force_spread = 1.5;
  double localise_settle_fraction = 0.5;   // the plateau starts this far into the event
  double localise_refine_interval = 0.5;   // [s]
  // The settings the user gave (by name), where that changes the meaning: gp_input (a
  // given one must match gp.yaml's record) and localise_covariance (a given one must not
  // contradict localise_with_model_error). SetEstimatorSetting fills it.
  std::set<std::string> given;
};

// Every setting by name, for generic setters (the Python keyword arguments).
struct EstimatorSettingField {
  const char* name;
  std::variant<double EstimatorSettings::*, int EstimatorSettings::*, bool EstimatorSettings::*,
               std::string EstimatorSettings::*>
      member;
};
const std::vector<EstimatorSettingField>& EstimatorSettingFields();
// The field called `name`, or nullptr.
const EstimatorSettingField* FindEstimatorSetting(const std::string& name);

// The options of EstimatorSettings: parses the names, reads the GP and gains files they
// name (a GP's input record sets gp_input and gp_u_scale unless given, and a different
// given one is refused) and validates them for `model`. Throws InputError naming the flag
// (and the file). *warnings (optional) gets what softdob_estimate prints as warnings.
EstimatorOptions EstimatorOptionsFromSettings(const EstimatorSettings& s, const Model& model,
                                              std::vector<std::string>* warnings = nullptr);

// The change test's onset threshold from the covariance's calibration (o->covariance's
// change counts) at s.false_event_rate, unless s.change_threshold is given or the
// detector is the threshold test. Without a calibration for the test's settings it keeps
// the union bound and says so in *warnings. Returns a description for summary.json.
std::string ApplyChangeCalibration(const EstimatorSettings& s, EstimatorOptions* o,
                                   std::vector<std::string>* warnings);

// A log for the estimator: ReadMotionLog with s.max_gap.
MotionLog ReadEstimatorLog(const std::string& path, const Model& model, const EstimatorSettings& s);

// Calibrates the covariance model on a contact-free log through `options`' observer, as
// softdob_estimate --calibration_log does: the hold tolerance from the log unless given
// (input_scales.h), the calibration settings of `s`. Throws InputError naming the log when
// it cannot calibrate or the result is unusable. *warnings gets the warnings (merged holds,
// rejected samples, holds too short).
CovarianceCalibration CalibrateCovarianceFromLog(const Model& model, const EstimatorOptions& options,
                                                 const MotionLog& log, const EstimatorSettings& s,
                                                 std::vector<std::string>* warnings);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_ESTIMATOR_SETTINGS_H_
