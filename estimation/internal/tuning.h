#ifndef SOFTDOB_ESTIMATION_INTERNAL_TUNING_H_
#define SOFTDOB_ESTIMATION_INTERNAL_TUNING_H_

// Tuning of the gain schedule (gain_schedule.h) over a set of simulated scenarios with
// NLopt: a bounded global stage (GN_DIRECT_L or GN_CRS2_LM) then a local derivative-free
// stage (LN_BOBYQA or LN_SBPLX) from the global stage's best point.
//
// Scenarios (MakeTuningScenarios) are simulated once (SimulateCases, in parallel) and
// cached; each objective evaluation runs one observer per case on `threads` std::threads,
// each writing only its own slot, and sums in case order: the value is bitwise independent
// of the thread count and deterministic for a given seed.
//
// Objective, per case c (contact at t_c, duration T, steady window W at the end):
//     J_c = w_error  * int_0^{T-W} ||tau_hat - tau_ext||_2 dt                 [N s]
//         + w_false  * time before t_c with ||tau_hat||_inf > threshold       [s]
//         + w_delay  * (first t >= t_c with ||tau_hat||_inf > threshold) - t_c [s]
//         + w_steady * max(0, e_ss - e_ss,ref)   (|e_ss - e_ss,ref| if matched)  [N]
// with e_ss the RMS of tau_hat - tau_ext over the steady window and e_ss,ref that of the
// reference gains (the paper's): the tuned gains may not buy transient speed with worse
// steady-state accuracy (or, with match_steady_state, must have the same). J = sum_c J_c. An observer run with a non-finite estimate or
// rejected samples (divergence) gives J = +inf; the tuner records it and goes on.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "estimation/gain_schedule.h"
#include "problems/simulator.h"

namespace softdob {

// --- Scenario sets -------------------------------------------------------------------

// SPEC: comma-separated KIND:COUNT, e.g. "sim1:4,sim2:2,steps:4". In every kind the arm
// rests with u = 0 until the first step in u at t = 0.5 s (the paper steps u at t = 0,
// where the observer starts: it would then never see u change, which the quiet-input
// schedule needs). Kinds:
//   sim1  the paper's Simulation 1 input, a step load tau_ext ~ U(-load_max, load_max)
//         per coordinate at t_c ~ U(8, 11) s;
//   sim2  Simulation 2: a Cartesian force [a, b, 0], a, b ~ U(-force_max, force_max) N at
//         the middle of segment 2 (the last segment if fewer) at t_c ~ U(8, 11) s;
//   steps as sim1, with u ~ U(-u_max, u_max) per input stepping at 0.5, U(3, 6) s and
//         t_c + U(3, 5) s (while in contact).
// Every random number comes from (seed, case index): a set is reproducible, and two seeds
// give disjoint draws (train vs held-out).
struct ScenarioSetOptions {
  struct Entry {
    std::string kind;
    int count = 0;
  };
  std::vector<Entry> entries;
  uint64_t seed = 1;
  double q_noise_std = 0.0;  // [m], measurement noise on q (seeded per case)
  double u_max = 0.08;       // [units of u] for "steps"; sim1/sim2 use the paper's u
  double load_max = 0.3;     // [N] per coordinate (sim1, steps)
  double force_max = 1.0;    // [N] (sim2)
  double duration = 24.0;    // [s], >= 20
  bool IsValid(std::string* error) const;
};
// Throws InputError (field `field`) on a malformed SPEC: unknown kind, COUNT not a positive
// integer, empty.
std::vector<ScenarioSetOptions::Entry> ParseScenarioSpec(const std::string& spec,
                                                         const std::string& field = "--scenarios");
// The scenarios, with `model`. sim1 and sim2 use the paper's input pattern on any model:
// +-0.625 u_max alternating over the inputs (the paper's [0.05, -0.05] per segment at the
// default u_max = 0.08 N m). Throws InputError when `model` fails ValidateModel (field
// "model"), when options are invalid (field "scenario set"), or sim2 on a model without
// segments.
std::vector<Scenario> MakeTuningScenarios(const Model& model, const ScenarioSetOptions& options);

struct TuningCase {
  std::string name;
  SimulationLog log;
  Model model;
  double contact_time = 0.0;  // [s]
};
// Simulates each scenario once (`threads` std::threads). A scenario whose simulation fails
// (diverges, step too small) is left out and described in *failures (may be null).
std::vector<TuningCase> SimulateCases(const std::vector<Scenario>& scenarios, int threads,
                                      std::vector<std::string>* failures);

// --- Objective -----------------------------------------------------------------------

struct ObjectiveConfig {
  double w_error = 1.0;               // per N s of integrated transient error
  double w_false_alarm = 1.0;         // per s of false detection before contact
  double w_delay = 1.0;               // per s of detection delay
  double w_steady = 1000.0;           // per N of steady-state RMS error above the reference
  // false: penalise e_ss above e_ss,ref only ("no worse"); true: penalise |e_ss - e_ss,ref|
  // (compare at equal steady-state accuracy: with measurement noise e_ss grows with the
  // steady-state gamma, so this pins it to the reference's).
  bool match_steady_state = false;
  double detection_threshold = 0.05;  // [N], on ||tau_hat||_inf
  double steady_window = 3.0;         // [s] at the end of each case
  double max_delay = 5.0;             // [s], the delay charged when never detected
  int threads = 2;                    // >= 1
  bool IsValid(std::string* error) const;
};

struct CaseMetrics {
  std::string name;
  double transient_error = 0.0;   // [N s]
  double steady_state_rms = 0.0;  // [N]
  double false_alarm_time = 0.0;  // [s]
  int false_alarms = 0;           // episodes (rising edges) of false detection
  double detection_delay = 0.0;   // [s] (max_delay when never detected)
  bool diverged = false;
  double cost = 0.0;              // J_c (+inf when diverged)
};

struct ObjectiveValue {
  double value = 0.0;  // J (+inf when any case diverged)
  std::vector<CaseMetrics> cases;
  // Sums over the cases.
  double transient_error = 0.0;
  double steady_state_rms_max = 0.0;
  int false_alarms = 0;
  double detection_delay_mean = 0.0;
  int diverged_cases = 0;
};

class TuningObjective {
 public:
  // Evaluates `reference` once for e_ss,ref. Throws InputError on an invalid config (field
  // "objective config", the message naming the member) or an empty case set (field "cases").
  TuningObjective(std::vector<TuningCase> cases, const ObjectiveConfig& config,
                  const GainScheduleParams& reference);
  // Thread-safe (const, no shared mutable state). Invalid params give +inf.
  ObjectiveValue Evaluate(const GainScheduleParams& params) const;
  const ObjectiveValue& reference() const { return reference_; }
  const std::vector<TuningCase>& cases() const { return cases_; }
  const ObjectiveConfig& config() const { return config_; }

 private:
  CaseMetrics EvaluateCase(int c, const GainScheduleParams& params) const;
  std::vector<TuningCase> cases_;
  ObjectiveConfig config_;
  std::vector<double> reference_ss_;
  ObjectiveValue reference_;
};

// --- Bounded minimisation (NLopt) ------------------------------------------------------

struct TunerOptions {
  std::string global_algorithm = "GN_DIRECT_L";  // or GN_CRS2_LM
  std::string local_algorithm = "LN_BOBYQA";     // or LN_SBPLX
  int max_evaluations = 300;     // total, both stages, plus the start point; >= 2
  double global_fraction = 0.6;  // of max_evaluations for the global stage, in [0, 1]
  double max_seconds = 600.0;    // wall time for both stages [s], > 0
  double local_xtol = 1e-4;      // relative x tolerance of the local stage
  uint64_t seed = 1;             // NLopt's random generator (GN_CRS2_LM)
  int progress_every = 10;       // a progress line every this many evaluations (0: none)
  // Receives progress lines (default: none).
  std::function<void(const std::string&)> progress;
  bool IsValid(std::string* error) const;
};

struct MinimizeResult {
  std::vector<double> x;      // best point
  double value = 0.0;         // f(x)
  double initial_value = 0.0;  // f(x0)
  int evaluations = 0;
  int infinite_evaluations = 0;  // NaN or inf (scored +inf)
  int global_evaluations = 0;
  double seconds = 0.0;
  std::string stop_reason;
};

// Minimises f over the box [lower, upper] (sizes equal, lower < upper, x0 inside;
// CHECKed): f(x0) first, then the global stage, then the local stage from the best point
// so far. f returning NaN or inf counts as +inf (NLopt gets a large finite penalty) and
// the search continues; NLopt failures (roundoff, forced stop at the time budget) keep the
// best point. on_improvement(x, value) is called on every new best (may be empty). Throws
// InputError on invalid options (unknown algorithm).
MinimizeResult MinimizeBounded(const std::function<double(const std::vector<double>&)>& f,
                               const std::vector<double>& lower, const std::vector<double>& upper,
                               const std::vector<double>& x0, const TunerOptions& options,
                               const std::function<void(const std::vector<double>&, double)>&
                                   on_improvement = {});

// --- Gain tuning -----------------------------------------------------------------------

// Which parameters of GainScheduleParams are searched, each on a log10 scale within
// [lower, upper] (positive). The enabled flags are taken from `base`; the parameters of
// disabled parts are not searched.
struct GainSpace {
  struct Dimension {
    std::string name;  // gamma0, pole, weight, force_scale, input_pole, input_scale, raise,
                       // velocity_scale, boost
    double lower = 0.0, upper = 0.0;  // in the parameter's units, 0 < lower < upper
  };
  GainScheduleParams base;
  std::vector<Dimension> dims;
  // x (log10 values, size dims) -> params; ToVector clamps into the bounds. Both CHECK
  // that every dimension names a parameter (TuneGains throws InputError first).
  GainScheduleParams FromVector(const std::vector<double>& x) const;
  std::vector<double> ToVector(const GainScheduleParams& p) const;
};
// The default space for `base`'s enabled parts: gamma0 [1, 100] 1/s, pole [2, 50] 1/s,
// weight [0.1, 100] s^2/m, force_scale [1e-3, 10] N, input_pole [0.1, 20] 1/s,
// input_scale [1e-3, 1] * u_unit (these two when quiet_input or motion_boost is on), raise
// [0.01, 30], velocity_scale [1e-4, 1] m/s, boost [0.01, 30]. Throws InputError (field
// "u_unit") unless u_unit is positive and finite.
GainSpace DefaultGainSpace(const GainScheduleParams& base, double u_unit = 1.0);

struct TuneResult {
  GainScheduleParams start, best;
  ObjectiveValue before, after;
  MinimizeResult search;
};
// Minimises objective.Evaluate over `space` from `start`. With out_dir non-empty, every
// improvement writes out_dir/gains.yaml and out_dir/best.json (atomically) so that an
// interrupted job leaves its best point. Throws InputError on a space without dimensions,
// with an unknown parameter name or bounds not 0 < lower < upper < inf (field
// "gain space NAME"), or on invalid options (MinimizeBounded).
TuneResult TuneGains(const TuningObjective& objective, const GainSpace& space,
                     const GainScheduleParams& start, const TunerOptions& options,
                     const std::string& out_dir = "");

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_INTERNAL_TUNING_H_
