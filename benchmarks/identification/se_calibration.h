#ifndef SOFTDOB_BENCHMARKS_IDENTIFICATION_SE_CALIBRATION_H_
#define SOFTDOB_BENCHMARKS_IDENTIFICATION_SE_CALIBRATION_H_
// Are the identification's standard errors the spread of its estimates? Seeded repeats of
// an arm's identification log on its MuJoCo twin (problems/mujoco_twin.h, the protocol's
// runs of problems/mujoco_protocol.h); softdob::Identify on each (softdob_identify's
// defaults plus the rest threshold); per parameter the spread of the estimates (sample
// standard deviation over the repeats) over the mean reported standard error, classic and
// sandwich (identification/identify.h 3, 3b). Shared by ident_se_calibration and
// softdob_reproduce's ident group (ident.se_calibration.soft_arm.*).
//
// What is reseeded: repeat r (1..R) always draws the motion-capture noise from seed r;
// with reseed_inputs also the log's random inputs from seed 1000 + r (training_seed of the
// training run's random holds, eval_seed of the holds run): a new log as a user would
// record it, not the same log with new noise. With R repeats a spread is uncertain by
// about 1 / sqrt(2 (R - 1)) (25 % at R = 8).
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "identification/identify.h"
#include "problems/model_io.h"
#include "problems/mujoco_protocol.h"
#include "problems/mujoco_twin.h"

namespace softdob::se_calibration {

struct Options {
  std::string model_file;  // with twin: and evaluation: sections
  int repeats = 8;         // >= 2
  // "training": the 9 fixed holds, then random_holds random ones; "holds": random_holds
  // random holds only (the holds run, hold_time long each).
  std::string run = "training";
  int random_holds = 0;
  bool reseed_inputs = false;
  double rest_threshold = 2e-3;  // [m] softdob_identify's --rest_threshold
  bool transients = true;
  bool full_dynamics = false;
  bool quick_protocol = false;  // the protocol's Quick() variant
  // Repeat r draws from seeds seed_offset + r (mocap noise) and 1000 + seed_offset + r
  // (inputs). 200 is the identification evaluation range, the claims' (kEvaluationOffset);
  // 0 and 100 are tuning ranges (0 chose the experiment, 100 was looked at after).
  int seed_offset = 0;
  // Runs fn(r) for r in [0, repeats) (default: in order on this thread); fn writes only
  // its own slot.
  std::function<void(int, const std::function<void(int)>&)> parallel_for;
};

// The claims' seed offset (Options::seed_offset): a range no experiment was chosen on.
constexpr int kEvaluationOffset = 200;

struct Row {
  std::string name;
  double mean = 0, spread = 0, classic = 0, sandwich = 0;  // classic, sandwich: mean SE
  double sandwich_sd = 0;    // sample sd of the reported sandwich SE over the repeats
  bool identifiable = true;  // in every repeat, with a finite classic SE
};

struct Result {
  std::vector<Row> rows;
  double median_classic = NAN, median_sandwich = NAN;  // over identifiable rows
  int classic_count = 0, sandwich_count = 0;
  std::vector<double> fit_seconds;  // per repeat
};

inline double MedianOf(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// spread / mean SE over the identifiable rows of one kind (names starting with prefix,
// "damping." or "stiffness."), for the sandwich or the classic SE: their median and the
// worst factor max(ratio, 1 / ratio), so that an SE too small and one too large count alike.
struct KindSummary {
  int count = 0;
  double median = NAN, worst = NAN;
  std::string worst_name;    // the parameter of the worst factor (up to its first space)
  double worst_ratio = NAN;  // its spread / SE: > 1 the SE is too small, < 1 too large
};

inline KindSummary SummariseKind(const Result& res, const std::string& prefix, bool sandwich) {
  KindSummary k;
  std::vector<double> ratios;
  for (const Row& row : res.rows) {
    const double ratio = row.spread / (sandwich ? row.sandwich : row.classic);
    if (row.name.rfind(prefix, 0) != 0 || !row.identifiable || !std::isfinite(ratio)) continue;
    ratios.push_back(ratio);
    const double factor = std::max(ratio, 1.0 / ratio);
    if (!(factor <= k.worst)) {  // also the first (worst is NaN)
      k.worst = factor;
      k.worst_ratio = ratio;
      k.worst_name = row.name.substr(0, row.name.find(' '));
    }
  }
  k.count = static_cast<int>(ratios.size());
  k.median = MedianOf(ratios);
  return k;
}

// The log of repeat r (1-based).
inline IdentLog RepeatLog(const MujocoTwin& twin, MujocoProtocolOptions protocol,
                          const Options& o, int r) {
  protocol.training_random_holds = o.run == "training" ? o.random_holds : 0;
  if (o.run == "holds") {
    protocol.eval_holds = o.random_holds;
    protocol.eval_hold_time = protocol.hold_time;
  }
  const int seed = o.seed_offset + r;
  if (o.reseed_inputs) (o.run == "holds" ? protocol.eval_seed : protocol.training_seed) = 1000 + seed;
  MujocoRun run = MakeMujocoExperiment(twin, protocol, o.run);
  run.mocap_seed = seed;
  const MujocoLog sim = twin.Simulate(run);
  CHECK(sim.ok) << sim.error;
  IdentLog log;
  log.name = o.run + " seed " + std::to_string(seed);
  log.t = sim.t;
  log.q = sim.q;
  log.u = sim.u;
  return log;
}

// The experiment's twin and protocol, a fit per repeat and the summary of all fits.
class Experiment {
 public:
  explicit Experiment(const Options& o)
      : o_(o),
        nominal_(ReadModelFile(o.model_file)),
        twin_(nominal_, ReadMujocoTruthOptions(o.model_file, nominal_.num_segments())),
        protocol_(ReadMujocoProtocolOptions(o.model_file)) {
    CHECK_GE(o.repeats, 2);
    CHECK(o.run == "training" || o.run == "holds") << o.run;
    if (o.quick_protocol) protocol_ = protocol_.Quick();
    io_.rest.q_threshold = o.rest_threshold;
    io_.transients = o.transients;
    io_.full_dynamics = o.full_dynamics;
  }
  // Simulates and identifies repeat k (0-based; seeds k + 1). Thread-safe.
  IdentificationResult Fit(int k) const {
    return Identify(nominal_, {RepeatLog(twin_, protocol_, o_, k + 1)}, io_);
  }
  Result Summarise(const std::vector<IdentificationResult>& fits) const;

 private:
  Options o_;
  Model nominal_;
  MujocoTwin twin_;
  MujocoProtocolOptions protocol_;
  IdentificationOptions io_;
};

inline Result Experiment::Summarise(const std::vector<IdentificationResult>& fits) const {
  const int n = static_cast<int>(fits.size());
  Result res;
  std::vector<double> classic_ratio, sandwich_ratio;
  for (const IdentificationResult& f : fits) res.fit_seconds.push_back(f.seconds);
  for (size_t i = 0; i < fits[0].parameters.size(); ++i) {
    Row row;
    row.name = fits[0].parameters[i].name;
    std::vector<double> v;
    for (const IdentificationResult& f : fits) {
      const ParameterEstimate& p = f.parameters[i];
      row.identifiable = row.identifiable && p.identifiable && std::isfinite(p.std_error);
      v.push_back(p.value);
      row.classic += p.std_error / n;
      row.sandwich += p.std_error_sandwich / n;
      row.mean += p.value / n;
    }
    double var = 0, sandwich_var = 0;
    for (double x : v) var += (x - row.mean) * (x - row.mean) / (n - 1);
    for (const IdentificationResult& f : fits) {
      const double d = f.parameters[i].std_error_sandwich - row.sandwich;
      sandwich_var += d * d / (n - 1);
    }
    row.spread = std::sqrt(var);
    row.sandwich_sd = std::sqrt(sandwich_var);
    res.rows.push_back(row);
    if (!row.identifiable) continue;
    classic_ratio.push_back(row.spread / row.classic);
    if (std::isfinite(row.sandwich)) sandwich_ratio.push_back(row.spread / row.sandwich);
  }
  res.median_classic = MedianOf(classic_ratio);
  res.median_sandwich = MedianOf(sandwich_ratio);
  res.classic_count = static_cast<int>(classic_ratio.size());
  res.sandwich_count = static_cast<int>(sandwich_ratio.size());
  return res;
}

inline Result Run(const Options& o) {
  const Experiment e(o);
  std::vector<IdentificationResult> fits(o.repeats);
  auto one = [&](int k) { fits[k] = e.Fit(k); };
  if (o.parallel_for) {
    o.parallel_for(o.repeats, one);
  } else {
    for (int k = 0; k < o.repeats; ++k) one(k);
  }
  return e.Summarise(fits);
}

}  // namespace softdob::se_calibration

#endif  // SOFTDOB_BENCHMARKS_IDENTIFICATION_SE_CALIBRATION_H_
