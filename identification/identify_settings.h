#ifndef SOFTDOB_IDENTIFICATION_IDENTIFY_SETTINGS_H_
#define SOFTDOB_IDENTIFICATION_IDENTIFY_SETTINGS_H_

// The identification's settings by name (issue 23): softdob_identify's flags and the Python
// module's keyword arguments of softdob.identify, with the same names, defaults and checks
// (estimation/estimator_settings.h is the estimator's counterpart).
//
//   softdob::IdentifySettings s;  s.stiffness = "per_segment";  s.rest_threshold = 2e-3;
//   softdob::IdentificationOptions o = softdob::IdentificationOptionsFromSettings(s, "init.yaml");
//   softdob::IdentificationResult r = softdob::Identify(initial, logs, o);

#include <string>
#include <variant>
#include <vector>

#include "identification/identify.h"

namespace softdob {

struct IdentifySettings {
  std::string stiffness;      // per_coordinate or per_segment; "": the model file's, else per_coordinate
  std::string actuation;      // fixed, global or per_chamber; "": the model file's, else fixed
  double rest_threshold = 1e-4;  // [m]
  double rest_dwell = 1.0;       // [s]
  std::string loss = "none";     // none, huber, cauchy
  double loss_scale = 1e-2;      // [m]
  bool transients = true;
  double transient_window = 3.0;  // [s]
  int shooting_interval = 0;
  bool full_dynamics = false;
  int sensitivity_refresh = 10;
  std::string integrator = "auto";  // auto, rk4, sdirk2
  int substeps = 0;
  double transient_time_constants = 5.0;
  double rank_tolerance = 1e-7;
  int threads = 1;
  double prior_sd = -1;           // < 0: the model file's identification.priors.default_sd
  bool consistency_check = true;
  bool verbose = false;
  double max_gap = 1.0;           // [s] of the logs read; 0: no limit
};

struct IdentifySettingField {
  const char* name;
  std::variant<double IdentifySettings::*, int IdentifySettings::*, bool IdentifySettings::*,
               std::string IdentifySettings::*>
      member;
};
const std::vector<IdentifySettingField>& IdentifySettingFields();

// The options of the settings and of the model file's optional `identification:` section
// (stiffness, actuation, priors; settings given here override it). model_file "" : no
// section. Throws InputError naming the flag or the file's field.
IdentificationOptions IdentificationOptionsFromSettings(const IdentifySettings& s,
                                                        const std::string& model_file);

}  // namespace softdob

#endif  // SOFTDOB_IDENTIFICATION_IDENTIFY_SETTINGS_H_
