// Step 4 of identify.h: refits per group of the data and the homogeneity test of each
// parameter across the groups.
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "identification/identify.h"
#include "problems/errors.h"

namespace softdob {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Upper 0.0027 quantile of the chi-square distribution with `dof` >= 1 degrees of freedom
// (the two-sided 3-sigma level): 3^2 = 9 for 1 dof (Q = z^2), else the Wilson-Hilferty
// cube-root approximation dof (1 - 2 / (9 dof) + z sqrt(2 / (9 dof)))^3 with z = 2.7822,
// the standard normal's upper 0.0027 point (11.98 for 2 dof against the exact 11.83: on the
// safe side, and closer for more dof).
double ChiSquareThreeSigma(int dof) {
  if (dof == 1) return 9.0;
  constexpr double kZ = 2.7822;
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1 - a + kZ * std::sqrt(a), 3);
}

// Samples [begin, end) of a log, named `name`.
IdentLog SliceLog(const IdentLog& log, int begin, int end, const std::string& name) {
  IdentLog s;
  s.name = name;
  s.t = log.t.segment(begin, end - begin);
  s.q = log.q.middleRows(begin, end - begin);
  s.u = log.u.middleRows(begin, end - begin);
  return s;
}

// The groups of identify.h 4: each log when there are several, else the log cut at the
// input change nearest its middle sample (the middle itself when the input never changes).
std::vector<std::vector<IdentLog>> MakeGroups(const std::vector<IdentLog>& logs,
                                              std::string* description) {
  std::vector<std::vector<IdentLog>> groups;
  if (logs.size() >= 2) {
    for (const auto& log : logs) groups.push_back({log});
    *description = "the " + std::to_string(logs.size()) + " logs";
    return groups;
  }
  const IdentLog& log = logs[0];
  const int n = log.samples();
  int cut = n / 2;
  int best = n;
  for (int k = 1; k < n; ++k) {
    if ((log.u.row(k) - log.u.row(k - 1)).cwiseAbs().maxCoeff() > 0 &&
        std::abs(k - n / 2) < best) {
      best = std::abs(k - n / 2);
      cut = k;
    }
  }
  std::ostringstream d;
  d << "the two halves of " << log.name << " (cut at t = " << log.t[cut]
    << " s, an input change)";
  *description = d.str();
  groups.push_back({SliceLog(log, 0, cut, log.name + " (first half)")});
  groups.push_back({SliceLog(log, cut, n, log.name + " (second half)")});
  return groups;
}

// One group's refit: statics from the initial model (parameters by name; none when it
// cannot be fitted alone), then the damping on the whole data's statics `statics_model`
// (its damping the initial model's).
std::map<std::string, ParameterEstimate> RefitGroup(const Model& initial,
                                                    const Model& statics_model,
                                                    const std::vector<IdentLog>& logs,
                                                    const IdentificationOptions& options,
                                                    std::vector<std::string>* warnings) {
  std::map<std::string, ParameterEstimate> out;
  IdentificationOptions o = options;
  o.check_consistency = false;
  try {
    for (const auto& p : IdentifyStatics(initial, logs, o).parameters) out[p.name] = p;
  } catch (const InputError& e) {
    warnings->push_back("consistency check: the statics of " + logs[0].name +
                        " not refitted alone (" + e.what() + ")");
  }
  if (!options.transients) return out;
  IdentificationResult damping;
  damping.model = statics_model;
  damping.model.damping = initial.damping;
  try {
    IdentifyDamping(logs, o, &damping);
  } catch (const InputError& e) {
    warnings->push_back("consistency check: the damping of " + logs[0].name +
                        " not refitted alone (" + e.what() + ")");
  }
  for (const auto& p : damping.parameters) out[p.name] = p;
  return out;
}

// The standard error of ln v a group's estimate carries (identify.h 4), NaN when unknown.
double LogStdError(const ParameterEstimate& p) {
  if (!p.identifiable || !(p.value > 0)) return kNaN;
  double se = p.std_error;
  if (std::isfinite(p.std_error_sandwich)) se = std::max(se, p.std_error_sandwich);
  return se / p.value;
}

// Q and the flag of parameter `p` across the groups' estimates of it (all G of them
// needed), and the warning when flagged.
void TestHomogeneity(const std::vector<std::map<std::string, ParameterEstimate>>& fits,
                     const std::string& description, ParameterEstimate* p,
                     std::vector<std::string>* warnings) {
  std::vector<double> x, s;
  for (const auto& fit : fits) {
    const auto it = fit.find(p->name);
    if (it == fit.end()) return;
    const double se = LogStdError(it->second);
    if (!std::isfinite(se) || !(se > 0)) return;
    p->group_values.push_back(it->second.value);
    p->group_std_errors.push_back(se * it->second.value);
    x.push_back(std::log(it->second.value));
    s.push_back(se);
  }
  double wsum = 0, m = 0;
  for (size_t g = 0; g < x.size(); ++g) {
    wsum += 1 / (s[g] * s[g]);
    m += x[g] / (s[g] * s[g]);
  }
  m /= wsum;
  double q = 0;
  for (size_t g = 0; g < x.size(); ++g) q += std::pow((x[g] - m) / s[g], 2);
  p->consistency_statistic = q;
  p->consistency_threshold = ChiSquareThreeSigma(static_cast<int>(x.size()) - 1);
  p->inconsistent = q > p->consistency_threshold;
  if (!p->inconsistent) return;
  std::ostringstream w;
  w << p->name << ": the estimates from " << description << " (each refitted alone) disagree far beyond their "
    << "standard errors (";
  for (size_t g = 0; g < x.size(); ++g) {
    w << (g ? ", " : "") << p->group_values[g] << " +- " << p->group_std_errors[g];
  }
  w << " " << p->unit << "; chi-square " << q << " > " << p->consistency_threshold << " for "
    << x.size() - 1 << " dof): the model fits these data differently (model error, or the "
       "arm changed); neither standard error describes this estimate";
  warnings->push_back(w.str());
}

}  // namespace

void CheckConsistency(const Model& initial, const std::vector<IdentLog>& logs,
                      const IdentificationOptions& options, IdentificationResult* result) {
  CHECK(!logs.empty());
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::vector<IdentLog>> groups = MakeGroups(logs, &result->consistency_groups);
  std::vector<std::map<std::string, ParameterEstimate>> fits;
  for (const auto& g : groups) {
    fits.push_back(RefitGroup(initial, result->model, g, options, &result->warnings));
  }
  for (auto& p : result->parameters) {
    TestHomogeneity(fits, result->consistency_groups, &p, &result->warnings);
  }
  result->consistency_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result->seconds += result->consistency_seconds;
}

}  // namespace softdob
