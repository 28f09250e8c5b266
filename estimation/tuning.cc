#include "estimation/internal/tuning.h"

#include <glog/logging.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <sstream>
#include <thread>

#include "estimation/gains_io.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/signals.h"

namespace softdob {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Time of the first step in u [s]: the arm rests (u = 0) until then.
constexpr double kInputOn = 0.5;

// SplitMix64 of (seed, stream, index): the same numbers on every platform and thread.
uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

class CaseRandom {
 public:
  CaseRandom(uint64_t seed, uint64_t stream) : key_(Mix(Mix(seed) ^ (stream * 0xD1B54A32D192ED03ULL))) {}
  double Uniform(double lo, double hi) {
    const uint64_t r = Mix(key_ + 0x632BE59BD9B4E019ULL * (++index_));
    return lo + (hi - lo) * (static_cast<double>(r >> 11) * 0x1.0p-53);
  }
  uint64_t Bits() { return Mix(key_ ^ (0xA24BAED4963EE407ULL * (++index_))); }

 private:
  uint64_t key_;
  uint64_t index_ = 0;
};

// Runs fn(i) for i in [0, n) on `threads` std::threads; fn writes only its own slot.
void ParallelFor(int n, int threads, const std::function<void(int)>& fn) {
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) fn(i);
    });
  }
  for (auto& th : pool) th.join();
}

double Elapsed(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

// --- Scenario sets -------------------------------------------------------------------

bool ScenarioSetOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (entries.empty()) return fail("no scenarios");
  for (const Entry& e : entries) {
    if (e.kind != "sim1" && e.kind != "sim2" && e.kind != "steps") {
      return fail("unknown scenario kind '" + e.kind + "' (known: sim1, sim2, steps)");
    }
    if (e.count <= 0) return fail("count of " + e.kind + " must be positive");
  }
  if (!(q_noise_std >= 0 && std::isfinite(q_noise_std))) return fail("q_noise_std must be >= 0");
  if (!(u_max > 0 && std::isfinite(u_max))) return fail("u_max must be positive");
  if (!(load_max > 0 && std::isfinite(load_max))) return fail("load_max must be positive");
  if (!(force_max > 0 && std::isfinite(force_max))) return fail("force_max must be positive");
  if (!(duration >= 20.0 && std::isfinite(duration))) {
    return fail("duration must be >= 20 s, got " + std::to_string(duration));
  }
  return true;
}

std::vector<ScenarioSetOptions::Entry> ParseScenarioSpec(const std::string& spec,
                                                         const std::string& field) {
  std::vector<ScenarioSetOptions::Entry> out;
  if (spec.empty()) throw InputError("", 0, field, "empty; expected KIND:COUNT,... e.g. sim1:4");
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t colon = item.find(':');
    auto bad = [&](const std::string& why) {
      return InputError("", 0, field,
                        "expected KIND:COUNT (KIND sim1, sim2 or steps; COUNT >= 1), got '" +
                            item + "': " + why);
    };
    if (colon == std::string::npos) throw bad("no ':'");
    ScenarioSetOptions::Entry e;
    e.kind = item.substr(0, colon);
    if (e.kind != "sim1" && e.kind != "sim2" && e.kind != "steps") throw bad("unknown kind");
    const std::string count = item.substr(colon + 1);
    size_t used = 0;
    try {
      e.count = std::stoi(count, &used);
    } catch (const std::exception&) {
      throw bad("COUNT is not an integer");
    }
    if (used != count.size() || e.count < 1 || e.count > 10000) throw bad("COUNT out of range");
    out.push_back(e);
  }
  if (out.empty()) throw InputError("", 0, field, "no entries");
  return out;
}

std::vector<Scenario> MakeTuningScenarios(const Model& model, const ScenarioSetOptions& options) {
  if (const std::string e = ValidateModel(model); !e.empty()) throw InputError("", 0, "model", e);
  std::string error;
  if (!options.IsValid(&error)) throw InputError("", 0, "scenario set", error);
  const int nq = model.nq(), nu = model.nu();
  Eigen::VectorXd u_paper(nu);
  for (int i = 0; i < nu; ++i) u_paper[i] = (i % 2 == 0 ? 1.0 : -1.0) * 0.625 * options.u_max;
  std::vector<Scenario> out;
  int index = 0;
  for (const auto& entry : options.entries) {
    for (int k = 0; k < entry.count; ++k, ++index) {
      CaseRandom rng(options.seed, static_cast<uint64_t>(index));
      Scenario sc;
      sc.model = model;
      sc.name = entry.kind + "_" + std::to_string(k);
      sc.options.duration = options.duration;
      sc.options.q_noise_std = options.q_noise_std;
      sc.options.seed = rng.Bits();
      const double tc = rng.Uniform(8.0, 11.0);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nq);
      if (entry.kind == "sim1" || entry.kind == "steps") {
        Eigen::VectorXd tau(nq);
        for (int i = 0; i < nq; ++i) tau[i] = rng.Uniform(-options.load_max, options.load_max);
        sc.tau_ext = [tau, zero, tc](double t) { return t >= tc ? tau : zero; };
      }
      const Eigen::VectorXd u_zero = Eigen::VectorXd::Zero(nu);
      if (entry.kind == "sim1" || entry.kind == "sim2") {
        // The paper's step in u, kInputOn after the observer starts (see the header).
        sc.input = StepSignal(kInputOn, u_zero, u_paper);
        sc.breakpoints = {kInputOn, tc};
      }
      if (entry.kind == "sim2") {
        if (model.num_segments() < 1) throw InputError("", 0, "sim2", "the model has no segments");
        const Eigen::Vector3d f(rng.Uniform(-options.force_max, options.force_max),
                                rng.Uniform(-options.force_max, options.force_max), 0.0);
        const int seg = std::min(1, model.num_segments() - 1);
        sc.point_loads.push_back(
            {seg, 0.5, [f, tc](double t) { return t >= tc ? f : Eigen::Vector3d::Zero().eval(); }});
      }
      if (entry.kind == "steps") {
        const double t1 = rng.Uniform(3.0, 6.0), t2 = tc + rng.Uniform(3.0, 5.0);
        std::vector<Eigen::VectorXd> values(3, Eigen::VectorXd(nu));
        for (auto& v : values) {
          for (int i = 0; i < nu; ++i) v[i] = rng.Uniform(-options.u_max, options.u_max);
        }
        values.insert(values.begin(), u_zero);
        sc.input = SequenceSignal({0.0, kInputOn, t1, t2}, values);  // values[0] = 0
        sc.breakpoints = {kInputOn, t1, tc, t2};
        std::sort(sc.breakpoints.begin(), sc.breakpoints.end());
      }
      std::ostringstream d;
      d.precision(4);
      d << entry.kind << " case " << k << ", contact at " << tc << " s";
      sc.description = d.str();
      out.push_back(std::move(sc));
    }
  }
  return out;
}

std::vector<TuningCase> SimulateCases(const std::vector<Scenario>& scenarios, int threads,
                                      std::vector<std::string>* failures) {
  const int n = static_cast<int>(scenarios.size());
  std::vector<SimulationLog> logs(n);
  ParallelFor(n, threads, [&](int i) { logs[i] = Simulate(scenarios[i]); });
  std::vector<TuningCase> out;
  for (int i = 0; i < n; ++i) {
    const SimulationLog& log = logs[i];
    bool ok = log.ok && log.t.size() >= 2 && log.q.allFinite();
    if (ok) {
      // The contact time: the first sample with a non-zero ground-truth load.
      double tc = kInf;
      for (int k = 0; k < log.t.size(); ++k) {
        if (log.tau_ext.row(k).lpNorm<Eigen::Infinity>() > 1e-12) {
          tc = log.t[k];
          break;
        }
      }
      TuningCase c;
      c.name = scenarios[i].name;
      c.log = log;
      c.model = scenarios[i].model;
      c.contact_time = tc;
      out.push_back(std::move(c));
    } else if (failures != nullptr) {
      failures->push_back(scenarios[i].name + ": simulation failed (" +
                          (log.error.empty() ? std::string("non-finite q") : log.error) + ")");
    }
  }
  return out;
}

// --- Objective -----------------------------------------------------------------------

bool ObjectiveConfig::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  for (double w : {w_error, w_false_alarm, w_delay, w_steady}) {
    if (!(w >= 0 && std::isfinite(w))) return fail("weights must be >= 0 and finite");
  }
  if (!(detection_threshold > 0 && std::isfinite(detection_threshold))) {
    return fail("detection_threshold must be positive");
  }
  if (!(steady_window > 0 && std::isfinite(steady_window))) {
    return fail("steady_window must be positive");
  }
  if (!(max_delay > 0 && std::isfinite(max_delay))) return fail("max_delay must be positive");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
}

TuningObjective::TuningObjective(std::vector<TuningCase> cases, const ObjectiveConfig& config,
                                 const GainScheduleParams& reference)
    : cases_(std::move(cases)), config_(config) {
  std::string error;
  if (!config.IsValid(&error)) throw InputError("", 0, "objective config", error);
  if (cases_.empty()) {
    throw InputError("", 0, "cases", "no tuning cases (did every scenario fail to simulate?)");
  }
  reference_ss_.assign(cases_.size(), kInf);  // no steady-state penalty for the reference
  reference_ = Evaluate(reference);
  for (size_t c = 0; c < cases_.size(); ++c) {
    reference_ss_[c] = reference_.cases[c].steady_state_rms;
  }
  // The reference's own value with its steady-state penalty (zero by definition).
  reference_ = Evaluate(reference);
}

CaseMetrics TuningObjective::EvaluateCase(int c, const GainScheduleParams& params) const {
  const TuningCase& tc = cases_[c];
  CaseMetrics m;
  m.name = tc.name;
  auto diverged = [&]() {
    m.diverged = true;
    m.cost = kInf;
    return m;
  };
  std::unique_ptr<DisturbanceObserver> obs;
  try {
    obs = MakeScheduleObserver(tc.model, params);
  } catch (const InputError&) {
    return diverged();
  }
  const SimulationLog& log = tc.log;
  const EstimateLog est = RunObserver(obs.get(), log.t, log.q, log.u);
  if (est.rejected > 0 || !est.tau_hat.allFinite()) return diverged();
  const int n = static_cast<int>(log.t.size());
  const double t_end = log.t[n - 1];
  const double t_ss = t_end - config_.steady_window;
  const double thr = config_.detection_threshold;
  double ss_sum = 0.0;
  int ss_count = 0;
  bool above_prev = false, detected = false;
  for (int k = 0; k < n; ++k) {
    const double t = log.t[k];
    const double dt = k + 1 < n ? log.t[k + 1] - t : 0.0;
    const Eigen::VectorXd e = est.tau_hat.row(k) - log.tau_ext.row(k);
    const double est_inf = est.tau_hat.row(k).lpNorm<Eigen::Infinity>();
    if (t < t_ss) {
      // int ||tau_hat - tau_ext||_2 dt (left rectangles: the estimate holds over a sample)
      m.transient_error += e.norm() * dt;
    } else {
      ss_sum += e.squaredNorm();
      ss_count += static_cast<int>(e.size());
    }
    if (t < tc.contact_time) {
      const bool above = est_inf > thr;
      if (above) m.false_alarm_time += dt;
      if (above && !above_prev) ++m.false_alarms;
      above_prev = above;
    } else if (!detected && est_inf > thr) {
      detected = true;
      m.detection_delay = std::min(config_.max_delay, t - tc.contact_time);
    }
  }
  if (!detected) m.detection_delay = std::isfinite(tc.contact_time) ? config_.max_delay : 0.0;
  m.steady_state_rms = ss_count > 0 ? std::sqrt(ss_sum / ss_count) : 0.0;
  double ss_excess = 0.0;
  if (std::isfinite(reference_ss_[c])) {
    const double d = m.steady_state_rms - reference_ss_[c];
    ss_excess = config_.match_steady_state ? std::abs(d) : std::max(0.0, d);
  }
  m.cost = config_.w_error * m.transient_error + config_.w_false_alarm * m.false_alarm_time +
           config_.w_delay * m.detection_delay + config_.w_steady * ss_excess;
  if (!std::isfinite(m.cost)) return diverged();
  return m;
}

ObjectiveValue TuningObjective::Evaluate(const GainScheduleParams& params) const {
  ObjectiveValue v;
  const int n = static_cast<int>(cases_.size());
  v.cases.resize(n);
  ParallelFor(n, config_.threads, [&](int c) { v.cases[c] = EvaluateCase(c, params); });
  // Sums in case order: independent of the thread count.
  for (const CaseMetrics& m : v.cases) {
    v.value += m.cost;
    v.transient_error += m.transient_error;
    v.steady_state_rms_max = std::max(v.steady_state_rms_max, m.steady_state_rms);
    v.false_alarms += m.false_alarms;
    v.detection_delay_mean += m.detection_delay / n;
    v.diverged_cases += m.diverged ? 1 : 0;
  }
  if (v.diverged_cases > 0 || !std::isfinite(v.value)) v.value = kInf;
  return v;
}

// --- Bounded minimisation ------------------------------------------------------------

bool TunerOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (global_algorithm != "GN_DIRECT_L" && global_algorithm != "GN_CRS2_LM") {
    return fail("global algorithm must be GN_DIRECT_L or GN_CRS2_LM, got '" + global_algorithm +
                "'");
  }
  if (local_algorithm != "LN_BOBYQA" && local_algorithm != "LN_SBPLX") {
    return fail("local algorithm must be LN_BOBYQA or LN_SBPLX, got '" + local_algorithm + "'");
  }
  if (max_evaluations < 2) return fail("max_evaluations must be >= 2");
  if (!(global_fraction >= 0 && global_fraction <= 1)) {
    return fail("global_fraction must be in [0, 1]");
  }
  if (!(max_seconds > 0)) return fail("max_seconds must be positive");
  if (!(local_xtol > 0 && std::isfinite(local_xtol))) return fail("local_xtol must be positive");
  if (progress_every < 0) return fail("progress_every must be >= 0");
  return true;
}

namespace {

nlopt::algorithm AlgorithmFromName(const std::string& name) {
  if (name == "GN_DIRECT_L") return nlopt::GN_DIRECT_L;
  if (name == "GN_CRS2_LM") return nlopt::GN_CRS2_LM;
  if (name == "LN_BOBYQA") return nlopt::LN_BOBYQA;
  CHECK_EQ(name, "LN_SBPLX");
  return nlopt::LN_SBPLX;
}

struct SearchState {
  const std::function<double(const std::vector<double>&)>* f = nullptr;
  const std::function<void(const std::vector<double>&, double)>* on_improvement = nullptr;
  const TunerOptions* options = nullptr;
  std::chrono::steady_clock::time_point start;
  nlopt::opt* current = nullptr;
  const char* stage = "start";
  int budget = 0;       // evaluations allowed in total
  double penalty = 0.0;  // what NLopt sees for +inf
  MinimizeResult* result = nullptr;
  bool have_best = false;
  bool out_of_budget = false;
};

double Evaluate(SearchState* s, const std::vector<double>& x) {
  MinimizeResult& r = *s->result;
  double v = (*s->f)(x);
  ++r.evaluations;
  if (!std::isfinite(v)) {
    v = kInf;
    ++r.infinite_evaluations;
  }
  if (!s->have_best || v < r.value) {
    const bool first = !s->have_best;
    s->have_best = true;
    r.value = v;
    r.x = x;
    if (!first || std::isfinite(v)) {
      if (*s->on_improvement) (*s->on_improvement)(x, v);
    }
  }
  const TunerOptions& o = *s->options;
  if (o.progress && o.progress_every > 0 && r.evaluations % o.progress_every == 0) {
    std::ostringstream line;
    line.precision(6);
    line << "tune: eval " << r.evaluations << " (" << s->stage << ") f = " << v
         << ", best = " << r.value << ", " << r.infinite_evaluations << " inf, "
         << Elapsed(s->start) << " s";
    o.progress(line.str());
  }
  if (s->current != nullptr &&
      (r.evaluations >= s->budget || Elapsed(s->start) >= o.max_seconds)) {
    s->out_of_budget = true;
    s->current->force_stop();
  }
  return std::isfinite(v) ? v : s->penalty;
}

double NloptObjective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  CHECK(grad.empty()) << "derivative-free algorithms only";
  return Evaluate(static_cast<SearchState*>(data), x);
}

void RunStage(SearchState* s, nlopt::algorithm algorithm, const std::vector<double>& lower,
              const std::vector<double>& upper, int evaluations, double xtol,
              std::vector<double> x0) {
  if (evaluations <= 0 || s->out_of_budget) return;
  const double remaining = s->options->max_seconds - Elapsed(s->start);
  if (remaining <= 0) {
    s->out_of_budget = true;
    return;
  }
  nlopt::opt opt(algorithm, static_cast<unsigned>(lower.size()));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(NloptObjective, s);
  opt.set_maxeval(evaluations);
  opt.set_maxtime(remaining);
  if (xtol > 0) opt.set_xtol_rel(xtol);
  s->current = &opt;
  double f = 0.0;
  std::string reason;
  try {
    const nlopt::result res = opt.optimize(x0, f);
    switch (res) {
      case nlopt::MAXEVAL_REACHED: reason = "max evaluations"; break;
      case nlopt::MAXTIME_REACHED: reason = "max time"; break;
      case nlopt::XTOL_REACHED: reason = "x tolerance"; break;
      case nlopt::FTOL_REACHED: reason = "f tolerance"; break;
      default: reason = "success"; break;
    }
  } catch (const nlopt::forced_stop&) {
    reason = "budget";
  } catch (const nlopt::roundoff_limited&) {
    reason = "roundoff limited";
  } catch (const std::exception& e) {
    reason = std::string("nlopt failure: ") + e.what();
  }
  s->current = nullptr;
  s->result->stop_reason += std::string(s->result->stop_reason.empty() ? "" : "; ") + s->stage +
                            ": " + reason;
}

}  // namespace

MinimizeResult MinimizeBounded(const std::function<double(const std::vector<double>&)>& f,
                               const std::vector<double>& lower, const std::vector<double>& upper,
                               const std::vector<double>& x0, const TunerOptions& options,
                               const std::function<void(const std::vector<double>&, double)>&
                                   on_improvement) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("", 0, "tuner options", error);
  CHECK_EQ(lower.size(), upper.size());
  CHECK_EQ(lower.size(), x0.size());
  CHECK(!lower.empty());
  for (size_t i = 0; i < lower.size(); ++i) {
    CHECK_LT(lower[i], upper[i]) << "dimension " << i;
    CHECK(x0[i] >= lower[i] && x0[i] <= upper[i]) << "x0 outside the bounds in dimension " << i;
  }
  MinimizeResult r;
  SearchState s;
  s.f = &f;
  s.on_improvement = &on_improvement;
  s.options = &options;
  s.start = std::chrono::steady_clock::now();
  s.result = &r;
  s.budget = options.max_evaluations;
  nlopt::srand(options.seed);
  Evaluate(&s, x0);
  r.initial_value = r.value;
  s.penalty = std::isfinite(r.initial_value) ? 1e3 * (std::abs(r.initial_value) + 1.0) : 1e20;
  const int rest = options.max_evaluations - 1;
  const int global = static_cast<int>(std::lround(options.global_fraction * rest));
  s.stage = "global";
  RunStage(&s, AlgorithmFromName(options.global_algorithm), lower, upper, global, 0.0, x0);
  r.global_evaluations = r.evaluations - 1;
  s.stage = "local";
  RunStage(&s, AlgorithmFromName(options.local_algorithm), lower, upper,
           options.max_evaluations - r.evaluations, options.local_xtol, r.x);
  r.seconds = Elapsed(s.start);
  if (s.out_of_budget && r.stop_reason.find("budget") == std::string::npos) {
    r.stop_reason += "; budget reached";
  }
  return r;
}

// --- Gain tuning -----------------------------------------------------------------------

namespace {

double* Field(GainScheduleParams* p, const std::string& name) {
  if (name == "gamma0") return &p->gamma0;
  if (name == "pole") return &p->pole;
  if (name == "weight") return &p->weight;
  if (name == "force_scale") return &p->force_scale;
  if (name == "input_pole") return &p->input_pole;
  if (name == "input_scale") return &p->input_scale;
  if (name == "raise") return &p->raise;
  if (name == "velocity_scale") return &p->velocity_scale;
  if (name == "boost") return &p->boost;
  return nullptr;
}

// The field of `name`; CHECKs that it is one (TuneGains checks a space's names first).
double* KnownField(GainScheduleParams* p, const std::string& name) {
  double* f = Field(p, name);
  CHECK(f != nullptr) << "unknown gain parameter " << name;
  return f;
}

// Throws InputError (field "gain space NAME") on a dimension with an unknown name or bounds
// that are not 0 < lower < upper < inf, or (field "gain space") on a space without any.
void CheckGainSpace(const GainSpace& space) {
  if (space.dims.empty()) throw InputError("", 0, "gain space", "no dimension to search");
  for (const auto& d : space.dims) {
    GainScheduleParams p;
    if (Field(&p, d.name) == nullptr) {
      throw InputError("", 0, "gain space " + d.name,
                       "unknown gain parameter (known: gamma0, pole, weight, force_scale, "
                       "input_pole, input_scale, raise, velocity_scale, boost)");
    }
    if (!(d.lower > 0 && d.lower < d.upper && std::isfinite(d.upper))) {
      throw InputError("", 0, "gain space " + d.name,
                       "bounds must satisfy 0 < lower < upper < inf, got [" +
                           std::to_string(d.lower) + ", " + std::to_string(d.upper) + "]");
    }
  }
}

}  // namespace

GainScheduleParams GainSpace::FromVector(const std::vector<double>& x) const {
  CHECK_EQ(x.size(), dims.size());
  GainScheduleParams p = base;
  for (size_t i = 0; i < dims.size(); ++i) *KnownField(&p, dims[i].name) = std::pow(10.0, x[i]);
  return p;
}

std::vector<double> GainSpace::ToVector(const GainScheduleParams& p) const {
  std::vector<double> x(dims.size());
  GainScheduleParams q = p;
  for (size_t i = 0; i < dims.size(); ++i) {
    const double v = std::clamp(*KnownField(&q, dims[i].name), dims[i].lower, dims[i].upper);
    x[i] = std::log10(v);
  }
  return x;
}

GainSpace DefaultGainSpace(const GainScheduleParams& base, double u_unit) {
  if (!(u_unit > 0 && std::isfinite(u_unit))) {
    throw InputError("", 0, "u_unit", "must be positive and finite, got " + std::to_string(u_unit));
  }
  GainSpace s;
  s.base = base;
  s.dims.push_back({"gamma0", 1.0, 100.0});
  s.dims.push_back({"pole", 2.0, 50.0});
  if (base.desensitize) s.dims.push_back({"weight", 0.1, 100.0});
  if (base.dynamic_force) s.dims.push_back({"force_scale", 1e-3, 10.0});
  if (base.quiet_input || base.motion_boost) {
    s.dims.push_back({"input_pole", 0.1, 20.0});
    s.dims.push_back({"input_scale", 1e-3 * u_unit, 1.0 * u_unit});
  }
  if (base.quiet_input) s.dims.push_back({"raise", 0.01, 30.0});
  if (base.motion_boost) {
    s.dims.push_back({"velocity_scale", 1e-4, 1.0});
    s.dims.push_back({"boost", 0.01, 30.0});
  }
  return s;
}

TuneResult TuneGains(const TuningObjective& objective, const GainSpace& space,
                     const GainScheduleParams& start, const TunerOptions& options,
                     const std::string& out_dir) {
  CheckGainSpace(space);
  TuneResult result;
  result.start = space.FromVector(space.ToVector(start));
  std::vector<double> lower, upper;
  for (const auto& d : space.dims) {
    lower.push_back(std::log10(d.lower));
    upper.push_back(std::log10(d.upper));
  }
  const auto start_time = std::chrono::steady_clock::now();
  if (!out_dir.empty()) EnsureWritableDir(out_dir);
  int evaluations = 0;
  auto f = [&](const std::vector<double>& x) {
    ++evaluations;
    return objective.Evaluate(space.FromVector(x)).value;
  };
  auto on_improvement = [&](const std::vector<double>& x, double value) {
    if (out_dir.empty()) return;
    const GainScheduleParams p = space.FromVector(x);
    const std::filesystem::path out(out_dir);
    WriteGainsFile((out / "gains.yaml").string(), p);
    nlohmann::json j;
    j["objective"] = value;
    j["evaluations"] = evaluations;
    j["seconds"] = Elapsed(start_time);
    j["gains"] = p.Describe();
    WriteFileAtomic((out / "best.json").string(), j.dump(2) + "\n");
  };
  result.search = MinimizeBounded(f, lower, upper, space.ToVector(result.start), options,
                                  on_improvement);
  result.best = space.FromVector(result.search.x);
  result.before = objective.Evaluate(result.start);
  result.after = objective.Evaluate(result.best);
  return result;
}

}  // namespace softdob
