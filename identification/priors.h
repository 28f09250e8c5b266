#ifndef SOFTDOB_IDENTIFICATION_PRIORS_H_
#define SOFTDOB_IDENTIFICATION_PRIORS_H_
// Optional priors on the identified parameters (issue 6): log-normal, i.e. Gaussian on
// the log-parameter theta = ln(value) that the fits use (parametrisation.h).
//
// Where they come from: the model file's `identification.priors` section,
//     identification:
//       priors:
//         default_sd: 0.3                      # every identified parameter, at its
//                                              # initial value, sd of ln(value) 0.3
//         stiffness.q4: {value: 4000, sd: 0.1} # SI value (N/m), sd of ln(value)
//         damping.q8: {sd: 0.5}                # value: the initial model's
// (keys: a parameter's name up to its first space, as summary.json lists them:
// stiffness.qI / stiffness.segmentS.bending|elongation, actuation.moment_slope /
// actuation.gain.uJ, damping.qI), and softdob_identify --prior_sd (default_sd).
// sd is the standard deviation of ln(value), about the relative standard deviation for
// small sd. How they enter the fits: identify.h.
#include <map>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace softdob {

struct ParameterPrior {
  double value = 0;  // SI (the parameter's unit in summary.json); <= 0: the initial value
  double sd = 0;     // standard deviation of ln(value), > 0
};

struct Priors {
  double default_sd = 0;  // > 0: a prior at the initial value for every parameter
                          // without an entry; 0: none
  std::map<std::string, ParameterPrior> by_name;
  std::string file;  // where they were read (error messages); may be empty
  bool empty() const { return default_sd == 0 && by_name.empty(); }
};

// Parses the `priors` map (`node` is it; `field` its path for messages, e.g.
// "identification.priors"). Throws InputError naming `file`, the line and the field for a
// non-map, a non-number, sd <= 0 or missing, value <= 0, or an unknown entry key.
Priors ParsePriors(const YAML::Node& node, const std::string& file, const std::string& field);

// The prior of the parameter called `name` (full name; the key is its text up to the
// first space), or sd = 0 when it has none. `initial` fills an unset value.
ParameterPrior FindPrior(const Priors& priors, const std::string& name, double initial);

// Throws InputError (priors.file, field "identification.priors.KEY") when an entry names
// none of `names` (the identified parameters' full names); the message lists them.
void CheckPriorNames(const Priors& priors, const std::vector<std::string>& names);

}  // namespace softdob

#endif  // SOFTDOB_IDENTIFICATION_PRIORS_H_
