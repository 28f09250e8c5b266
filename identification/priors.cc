#include "identification/priors.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <vector>

#include "problems/errors.h"

namespace softdob {
namespace {

int LineOf(const YAML::Node& n) {
  return n.IsDefined() && n.Mark().line >= 0 ? n.Mark().line + 1 : 0;
}

double Number(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n.IsScalar()) throw InputError(file, LineOf(n), field, "expected a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(file, LineOf(n), field, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) throw InputError(file, LineOf(n), field, "must be finite");
  return v;
}

std::string KeyOf(const std::string& name) { return name.substr(0, name.find(' ')); }

}  // namespace

Priors ParsePriors(const YAML::Node& node, const std::string& file, const std::string& field) {
  Priors p;
  p.file = file;
  if (!node.IsMap()) {
    throw InputError(file, LineOf(node), field,
                     "expected a map of parameter names to {value, sd}, and default_sd");
  }
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) {
      throw InputError(file, LineOf(kv.first), field, "keys must be parameter names");
    }
    const std::string key = kv.first.Scalar();
    const std::string f = field + "." + key;
    if (key == "default_sd") {
      p.default_sd = Number(kv.second, file, f);
      if (!(p.default_sd >= 0)) {
        throw InputError(file, LineOf(kv.second), f, "must be >= 0 (0: no default prior)");
      }
      continue;
    }
    if (!kv.second.IsMap()) {
      throw InputError(file, LineOf(kv.second), f, "expected {value: V, sd: S} or {sd: S}");
    }
    ParameterPrior prior;
    for (const auto& e : kv.second) {
      const std::string k = e.first.IsScalar() ? e.first.Scalar() : "";
      if (k == "value") {
        prior.value = Number(e.second, file, f + ".value");
        if (!(prior.value > 0)) {
          throw InputError(file, LineOf(e.second), f + ".value",
                           "must be > 0 (identified parameters are positive)");
        }
      } else if (k == "sd") {
        prior.sd = Number(e.second, file, f + ".sd");
        if (!(prior.sd > 0)) {
          throw InputError(file, LineOf(e.second), f + ".sd",
                           "must be > 0 (standard deviation of ln(value))");
        }
      } else {
        throw InputError(file, LineOf(e.first), f,
                         "unknown field '" + k + "' (expected value and sd)");
      }
    }
    if (!(prior.sd > 0)) throw InputError(file, LineOf(kv.second), f + ".sd", "required");
    p.by_name[key] = prior;
  }
  return p;
}

ParameterPrior FindPrior(const Priors& priors, const std::string& name, double initial) {
  ParameterPrior p;
  const auto it = priors.by_name.find(KeyOf(name));
  if (it != priors.by_name.end()) {
    p = it->second;
  } else {
    p.sd = priors.default_sd;
  }
  if (!(p.value > 0)) p.value = initial;
  return p;
}

void CheckPriorNames(const Priors& priors, const std::vector<std::string>& names) {
  std::set<std::string> keys;
  std::string list;
  for (const auto& n : names) {
    keys.insert(KeyOf(n));
    list += (list.empty() ? "" : ", ") + KeyOf(n);
  }
  for (const auto& [key, prior] : priors.by_name) {
    if (keys.count(key) == 0) {
      throw InputError(priors.file, 0, "identification.priors." + key,
                       "not an identified parameter of this model and parametrisation; "
                       "identified: " + list);
    }
  }
}

}  // namespace softdob
