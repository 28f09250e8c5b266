// softdob_tune: tunes the gain schedule of the general observer (eq. 3; gain_schedule.h)
// on simulated scenarios with NLopt (global then local stage; tuning.h).
//
//   softdob_tune --model=data/models/paper_simulation.yaml --scenarios=sim1:4,steps:4
//       --out=out/tune [--schedules=desensitize,dynamic_force,quiet_input,motion_boost]
//       [--max_evals=300 --max_seconds=600] [--heldout=steps:4 --heldout_seed=2]
//
// Writes OUT/gains.yaml (read by softdob_estimate --gains), OUT/best.json on every
// improvement while running, and OUT/summary.json at the end. Exit 0 on success, 2 on bad
// input (message on stderr).

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "estimation/gains_io.h"
#include "estimation/internal/tuning.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/internal/tool_main.h"
#include "problems/model_io.h"

DEFINE_string(model, "", "Model file (YAML, SI units; problems/model_io.h). Required.");
DEFINE_string(scenarios, "",
              "Tuning set: comma-separated KIND:COUNT with KIND sim1 (paper Simulation 1 input, "
              "random step load in configuration space), sim2 (Cartesian force at the middle of "
              "segment 2) or steps (random input steps before and after a random load). "
              "Required.");
DEFINE_uint64(seed, 1, "Seed of the tuning set (loads, contact times, inputs, noise).");
DEFINE_string(heldout, "",
              "Optional held-out set (same syntax as --scenarios), evaluated before/after "
              "with --heldout_seed.");
DEFINE_uint64(heldout_seed, 1001, "Seed of the held-out set; must differ from --seed.");
DEFINE_double(q_noise, 0.0, "Measurement noise on q, standard deviation [m], >= 0.");
DEFINE_double(u_max, 0.08,
              "Input amplitude [units of u: N m for paired torques, Pa for chambers], > 0; sim1 "
              "and sim2 use +-0.625 u_max (the paper's 0.05 N m at the default).");
DEFINE_double(load_max, 0.3, "Largest load per coordinate [N] (sim1, steps), > 0.");
DEFINE_double(force_max, 1.0, "Largest Cartesian force component [N] (sim2), > 0.");
DEFINE_double(duration, 24.0, "Length of each simulated case [s], >= 20.");
DEFINE_string(start, "",
              "Optional gains file to start from (default: the paper's eq. (12): gamma0 = 10 "
              "1/s, p = 10 1/s, w = 10 s^2/m). It is also the reference for the steady-state "
              "penalty.");
DEFINE_string(schedules, "desensitize,dynamic_force,quiet_input,motion_boost",
              "Schedules to search (comma-separated, any of desensitize, dynamic_force, "
              "quiet_input, motion_boost; empty: eq. (11), gamma0 and p only).");
DEFINE_double(w_error, 1.0, "Weight per N s of integrated transient error, >= 0.");
DEFINE_double(w_false, 1.0, "Weight per s of false detection before contact, >= 0.");
DEFINE_double(w_delay, 1.0, "Weight per s of detection delay, >= 0.");
DEFINE_double(w_steady, 1000.0,
              "Weight per N of steady-state RMS error above the start gains', >= 0.");
DEFINE_bool(match_steady_state, false,
            "Penalise any difference of the steady-state RMS error from the start gains' (compare "
            "at equal steady-state accuracy), not only an excess.");
DEFINE_double(threshold, 0.05, "Detection threshold on ||tau_hat||_inf [N], > 0.");
DEFINE_double(steady_window, 3.0, "Steady-state window at the end of each case [s], > 0.");
DEFINE_string(global, "GN_DIRECT_L", "Global stage: GN_DIRECT_L or GN_CRS2_LM.");
DEFINE_string(local, "LN_BOBYQA", "Local stage: LN_BOBYQA or LN_SBPLX.");
DEFINE_int32(max_evals, 300, "Objective evaluations in total, >= 2.");
DEFINE_double(global_fraction, 0.6, "Share of --max_evals for the global stage, in [0, 1].");
DEFINE_double(max_seconds, 600.0, "Wall-time budget of the search [s], > 0.");
DEFINE_int32(threads, 2, "Threads for simulation and objective evaluation, >= 1.");
DEFINE_int32(progress_every, 10, "A progress line on stderr every this many evaluations.");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");

namespace softdob {
namespace {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json("inf"); }

nlohmann::json ValueJson(const ObjectiveValue& v) {
  nlohmann::json j;
  j["objective"] = Num(v.value);
  j["transient_error_Ns"] = v.transient_error;
  j["steady_state_rms_max_N"] = v.steady_state_rms_max;
  j["false_alarms"] = v.false_alarms;
  j["detection_delay_mean_s"] = v.detection_delay_mean;
  j["diverged_cases"] = v.diverged_cases;
  nlohmann::json cases = nlohmann::json::array();
  for (const CaseMetrics& m : v.cases) {
    cases.push_back({{"name", m.name},
                     {"cost", Num(m.cost)},
                     {"transient_error_Ns", m.transient_error},
                     {"steady_state_rms_N", m.steady_state_rms},
                     {"false_alarm_time_s", m.false_alarm_time},
                     {"false_alarms", m.false_alarms},
                     {"detection_delay_s", m.detection_delay},
                     {"diverged", m.diverged}});
  }
  j["cases"] = cases;
  return j;
}

ScenarioSetOptions SetOptions(const std::string& spec, const std::string& field, uint64_t seed) {
  ScenarioSetOptions o;
  o.entries = ParseScenarioSpec(spec, field);
  o.seed = seed;
  o.q_noise_std = FLAGS_q_noise;
  o.u_max = FLAGS_u_max;
  o.load_max = FLAGS_load_max;
  o.force_max = FLAGS_force_max;
  o.duration = FLAGS_duration;
  if (std::string e; !o.IsValid(&e)) throw InputError("", 0, field, e);
  return o;
}

std::vector<TuningCase> Cases(const Model& model, const ScenarioSetOptions& o,
                              const std::string& what) {
  std::vector<std::string> failures;
  std::vector<TuningCase> cases =
      SimulateCases(MakeTuningScenarios(model, o), FLAGS_threads, &failures);
  for (const auto& f : failures) std::cerr << "softdob_tune: " << what << ": " << f << " (left out)\n";
  if (cases.empty()) throw InputError("", 0, what, "every scenario failed to simulate");
  return cases;
}

void ValidateFlags() {
  if (FLAGS_model.empty()) throw InputError("", 0, "--model", "a model file is required");
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  if (FLAGS_threads < 1) throw InputError("", 0, "--threads", "must be >= 1");
  if (!FLAGS_heldout.empty() && FLAGS_heldout_seed == FLAGS_seed) {
    throw InputError("", 0, "--heldout_seed", "must differ from --seed (a held-out set)");
  }
}

// `base` with exactly the schedules of --schedules switched on.
GainScheduleParams WithSchedules(GainScheduleParams base) {
  std::stringstream ss(FLAGS_schedules);
  std::string item;
  base.desensitize = base.dynamic_force = base.quiet_input = base.motion_boost = false;
  while (std::getline(ss, item, ',')) {
    if (item == "desensitize") {
      base.desensitize = true;
    } else if (item == "dynamic_force") {
      base.dynamic_force = true;
    } else if (item == "quiet_input") {
      base.quiet_input = true;
    } else if (item == "motion_boost") {
      base.motion_boost = true;
    } else if (!item.empty()) {
      throw InputError("", 0, "--schedules",
                       "unknown schedule '" + item +
                           "' (known: desensitize, dynamic_force, quiet_input, motion_boost)");
    }
  }
  return base;
}

ObjectiveConfig ObjectiveFromFlags() {
  ObjectiveConfig config;
  config.w_error = FLAGS_w_error;
  config.w_false_alarm = FLAGS_w_false;
  config.w_delay = FLAGS_w_delay;
  config.w_steady = FLAGS_w_steady;
  config.match_steady_state = FLAGS_match_steady_state;
  config.detection_threshold = FLAGS_threshold;
  config.steady_window = FLAGS_steady_window;
  config.threads = FLAGS_threads;
  if (std::string e; !config.IsValid(&e)) throw InputError("", 0, "--w_*/--threshold", e);
  return config;
}

TunerOptions TunerFromFlags() {
  TunerOptions topt;
  topt.global_algorithm = FLAGS_global;
  topt.local_algorithm = FLAGS_local;
  topt.max_evaluations = FLAGS_max_evals;
  topt.global_fraction = FLAGS_global_fraction;
  topt.max_seconds = FLAGS_max_seconds;
  topt.seed = FLAGS_seed;
  topt.progress_every = FLAGS_progress_every;
  topt.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  if (std::string e; !topt.IsValid(&e)) throw InputError("", 0, "--global/--local/--max_*", e);
  return topt;
}

// The start point: the reference gains with the searched extra schedules switched on at
// neutral values (g_dyn ~ 1, g_quiet ~ 1), so that it scores like the reference.
GainScheduleParams NeutralStart(const GainScheduleParams& base,
                                const GainScheduleParams& reference) {
  GainScheduleParams start_params = base;
  if (base.dynamic_force && !reference.dynamic_force) start_params.force_scale = 10.0;
  if (base.quiet_input && !reference.quiet_input) start_params.raise = 0.01;
  if (base.motion_boost && !reference.motion_boost) start_params.boost = 0.01;
  return start_params;
}

// summary.json but the held-out set and the wall time.
nlohmann::json TuneSummaryJson(const GainScheduleParams& reference, const TuningObjective& objective,
                               const TuneResult& r) {
  nlohmann::json j;
  j["model"] = FLAGS_model;
  j["scenarios"] = FLAGS_scenarios;
  j["seed"] = FLAGS_seed;
  j["q_noise_m"] = FLAGS_q_noise;
  j["weights"] = {{"error_per_Ns", FLAGS_w_error},     {"false_alarm_per_s", FLAGS_w_false},
                  {"delay_per_s", FLAGS_w_delay},      {"steady_per_N", FLAGS_w_steady},
                  {"match_steady_state", FLAGS_match_steady_state},
                  {"threshold_N", FLAGS_threshold},    {"steady_window_s", FLAGS_steady_window}};
  j["reference_gains"] = reference.Describe();
  j["start_gains"] = r.start.Describe();
  j["tuned_gains"] = r.best.Describe();
  j["search"] = {{"global", FLAGS_global},
                 {"local", FLAGS_local},
                 {"evaluations", r.search.evaluations},
                 {"global_evaluations", r.search.global_evaluations},
                 {"infinite_evaluations", r.search.infinite_evaluations},
                 {"seconds", r.search.seconds},
                 {"stop_reason", r.search.stop_reason}};
  j["objective_before"] = Num(r.before.value);
  j["objective_after"] = Num(r.after.value);
  j["reference"] = ValueJson(objective.reference());
  j["before"] = ValueJson(r.before);
  j["after"] = ValueJson(r.after);
  return j;
}

// The tuned gains against the reference on the held-out set.
nlohmann::json HeldOutJson(const Model& model, const ScenarioSetOptions& heldout_set,
                           const ObjectiveConfig& config, const GainScheduleParams& reference,
                           const GainScheduleParams& tuned_gains) {
  std::cerr << "softdob_tune: simulating the held-out set\n";
  TuningObjective held(Cases(model, heldout_set, "--heldout"), config, reference);
  const ObjectiveValue tuned = held.Evaluate(tuned_gains);
  std::cerr << "softdob_tune: held-out transient error ratio (tuned / reference) "
            << tuned.transient_error / held.reference().transient_error << "\n";
  return {{"scenarios", FLAGS_heldout},
          {"seed", FLAGS_heldout_seed},
          {"reference", ValueJson(held.reference())},
          {"tuned", ValueJson(tuned)},
          {"transient_error_ratio", tuned.transient_error / held.reference().transient_error}};
}

int Run() {
  const auto start = std::chrono::steady_clock::now();
  ValidateFlags();
  const GainScheduleParams reference =
      FLAGS_start.empty() ? PaperGains() : ReadGainsFile(FLAGS_start);
  const GainScheduleParams base = WithSchedules(reference);
  const ObjectiveConfig config = ObjectiveFromFlags();
  const TunerOptions topt = TunerFromFlags();
  const ScenarioSetOptions train_set = SetOptions(FLAGS_scenarios, "--scenarios", FLAGS_seed);
  ScenarioSetOptions heldout_set;
  if (!FLAGS_heldout.empty()) heldout_set = SetOptions(FLAGS_heldout, "--heldout", FLAGS_heldout_seed);
  EnsureWritableDir(FLAGS_out);
  const std::filesystem::path out(FLAGS_out);
  const Model model = ReadModelFile(FLAGS_model);
  if (const std::string e = ValidateModel(model); !e.empty()) throw InputError(FLAGS_model, 0, "", e);

  const GainSpace space = DefaultGainSpace(base, FLAGS_u_max / 0.08);
  std::cerr << "softdob_tune: simulating the tuning set\n";
  TuningObjective objective(Cases(model, train_set, "--scenarios"), config, reference);
  std::cerr << "softdob_tune: " << objective.cases().size() << " cases; reference objective "
            << objective.reference().value << "\n";
  const TuneResult r = TuneGains(objective, space, NeutralStart(base, reference), topt, FLAGS_out);
  WriteGainsFile((out / "gains.yaml").string(), r.best);

  nlohmann::json j = TuneSummaryJson(reference, objective, r);
  if (!FLAGS_heldout.empty()) j["heldout"] = HeldOutJson(model, heldout_set, config, reference, r.best);
  j["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");
  std::cout << "softdob_tune: objective " << r.before.value << " -> " << r.after.value << " in "
            << r.search.evaluations << " evaluations (" << r.search.seconds << " s); wrote "
            << (out / "gains.yaml").string() << ", summary.json\n"
            << "  " << r.best.Describe() << "\n";
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_tune",
      "Tune the gain schedule of the disturbance observer (eq. 3 with the eq. (12)\n"
      "desensitisation, a dynamic-force schedule, a quiet-input schedule and a motion-boost\n"
      "(contact-onset) schedule) on simulated\n"
      "scenarios with NLopt (global stage, then local derivative-free stage).\n"
      "  softdob_tune --model=M.yaml --scenarios=sim1:4,steps:4 --out=DIR\n"
      "      [--heldout=steps:4 --heldout_seed=1001] [--max_evals=300 --max_seconds=600]\n"
      "Units: gamma0, p, a in 1/s; w in s^2/m; f_ref in N; u_ref in units of u; v_ref in\n"
      "m/s; errors in N,\n"
      "integrated errors in N s, times in s. Writes DIR/gains.yaml (softdob_estimate\n"
      "--gains), DIR/best.json (on every improvement) and DIR/summary.json (objective\n"
      "before/after, per-scenario metrics, evaluations, time). Exit status: 0 success,\n"
      "2 bad input.",
      softdob::Run);
}
