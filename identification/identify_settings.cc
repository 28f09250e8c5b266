#include "identification/identify_settings.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "identification/priors.h"
#include "problems/errors.h"

namespace softdob {

const std::vector<IdentifySettingField>& IdentifySettingFields() {
  using S = IdentifySettings;
  static const std::vector<IdentifySettingField> fields = {
      {"stiffness", &S::stiffness},
      {"actuation", &S::actuation},
      {"rest_threshold", &S::rest_threshold},
      {"rest_dwell", &S::rest_dwell},
      {"loss", &S::loss},
      {"loss_scale", &S::loss_scale},
      {"transients", &S::transients},
      {"transient_window", &S::transient_window},
      {"shooting_interval", &S::shooting_interval},
      {"full_dynamics", &S::full_dynamics},
      {"sensitivity_refresh", &S::sensitivity_refresh},
      {"integrator", &S::integrator},
      {"substeps", &S::substeps},
      {"transient_time_constants", &S::transient_time_constants},
      {"rank_tolerance", &S::rank_tolerance},
      {"threads", &S::threads},
      {"prior_sd", &S::prior_sd},
      {"consistency_check", &S::consistency_check},
      {"verbose", &S::verbose},
      {"max_gap", &S::max_gap},
  };
  return fields;
}

namespace {

// The parametrisations and priors: the model file's identification section, then the settings.
void SetParametrisation(const IdentifySettings& s, const std::string& model_file,
                        IdentificationOptions* options) {
  std::string stiffness = "per_coordinate";
  std::string actuation = "fixed";
  if (!model_file.empty()) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(model_file);
    } catch (const YAML::Exception& e) {
      throw InputError(model_file, 0, "", e.what());
    }
    if (root["identification"]) {
      const YAML::Node id = root["identification"];
      if (id["stiffness"]) stiffness = id["stiffness"].as<std::string>();
      if (id["actuation"]) actuation = id["actuation"].as<std::string>();
      if (id["priors"]) options->priors = ParsePriors(id["priors"], model_file, "identification.priors");
    }
  }
  if (!std::isfinite(s.prior_sd)) throw InputError("", 0, "--prior_sd", "must be finite");
  if (s.prior_sd >= 0) options->priors.default_sd = s.prior_sd;
  options->priors.file = model_file;
  if (!s.stiffness.empty()) stiffness = s.stiffness;
  if (!s.actuation.empty()) actuation = s.actuation;
  if (!ParseStiffnessParametrisation(stiffness, &options->stiffness)) {
    throw InputError(model_file, 0, "identification.stiffness",
                     "expected per_coordinate or per_segment, got '" + stiffness + "'");
  }
  if (!ParseActuationParametrisation(actuation, &options->actuation)) {
    throw InputError(model_file, 0, "identification.actuation",
                     "expected fixed, global or per_chamber, got '" + actuation + "'");
  }
}

}  // namespace

IdentificationOptions IdentificationOptionsFromSettings(const IdentifySettings& s,
                                                        const std::string& model_file) {
  IdentificationOptions options;
  SetParametrisation(s, model_file, &options);
  options.rest.q_threshold = s.rest_threshold;
  options.rest.dwell = s.rest_dwell;
  options.loss = s.loss;
  options.loss_scale = s.loss_scale;
  options.transients = s.transients;
  options.shooting_interval = s.shooting_interval;
  options.full_dynamics = s.full_dynamics;
  options.transient_window = s.transient_window;
  options.sensitivity_refresh = s.sensitivity_refresh;
  options.substeps = s.substeps;
  if (s.integrator == "auto") {
    options.integrator = IdentificationOptions::Integrator::kAuto;
  } else if (s.integrator == "rk4") {
    options.integrator = IdentificationOptions::Integrator::kRk4;
  } else if (s.integrator == "sdirk2") {
    options.integrator = IdentificationOptions::Integrator::kSdirk2;
  } else {
    throw InputError("", 0, "--integrator", "expected auto, rk4 or sdirk2, got '" + s.integrator + "'");
  }
  options.transient_time_constants = s.transient_time_constants;
  options.rank_tolerance = s.rank_tolerance;
  options.num_threads = s.threads;
  options.verbose = s.verbose;
  options.check_consistency = s.consistency_check;
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw InputError("", 0, "options", invalid);
  if (!(s.max_gap >= 0)) throw InputError("", 0, "--max_gap", "must be >= 0 [s]");
  return options;
}

}  // namespace softdob
