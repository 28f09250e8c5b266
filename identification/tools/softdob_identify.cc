// softdob_identify: identifies stiffness, actuation and damping of a model from
// contact-free logs (identification/identify.h).
//
//   softdob_identify --model=INIT.yaml --logs=a.csv,b.csv --out=DIR
//
// Writes DIR/model.yaml (the identified model, same format as INIT.yaml) and
// DIR/summary.json. Exit codes: 0 success, 2 bad input (message on stderr).
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "identification/identify.h"
#include "identification/identify_settings.h"
#include "identification/priors.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/internal/tool_main.h"
#include "problems/model_io.h"

// softdob_identify's defaults are IdentifySettings' (identify_settings.h), which the Python
// module shares.
static const softdob::IdentifySettings kDefaults;

DEFINE_string(model, "", "Initial model file (YAML, SI units; problems/model_io.h). Required. "
                         "An optional section 'identification: {stiffness: per_segment, "
                         "actuation: per_chamber}' chooses the parametrisation.");
DEFINE_string(logs, "",
              "Comma-separated CSV logs: columns t [s], q0.. [m], u0.. [N m or Pa]; extra "
              "columns ignored. Required.");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_string(stiffness, kDefaults.stiffness.c_str(),
              "per_coordinate or per_segment (overrides the model file; default "
              "per_coordinate).");
DEFINE_string(actuation, kDefaults.actuation.c_str(),
              "fixed, global (one scale on the moment slope [N m/Pa]) or per_chamber "
              "(overrides the model file; default fixed; chambers models only).");
DEFINE_double(rest_threshold, kDefaults.rest_threshold, "Rest detector: max change of q over a rest phase [m], > 0.");
DEFINE_double(rest_dwell, kDefaults.rest_dwell, "Rest detector: minimum rest duration [s], >= 0.");
DEFINE_string(loss, kDefaults.loss.c_str(),
              "Robust loss on the statics residuals (a block per rest phase): none, huber or cauchy.");
DEFINE_double(loss_scale, kDefaults.loss_scale,
              "Robust loss scale [m], > 0: compared with a rest phase's whitened residual "
              "sqrt(samples) |J_q^-1 f|, its posture error from the model's equilibrium "
              "weighted by the square root of its samples (1e-2: quadratic up to 1 mm for "
              "100 samples).");
DEFINE_bool(transients, kDefaults.transients,
            "Also identify the damping: output error (shooting) on model (2) over the first "
            "--transient_window seconds after each input change or ramp, started from the linear "
            "equation-error estimate.");
DEFINE_double(transient_window, kDefaults.transient_window,
              "Seconds after each input change (the end of a ramp) fitted by the damping stage; "
              "<= 0: whole logs.");
DEFINE_int32(shooting_interval, kDefaults.shooting_interval,
             "Samples per shooting interval; 0: one per window (single shooting), >= 0.");
DEFINE_bool(full_dynamics, kDefaults.full_dynamics,
            "Fit the damping on the full model (1), state (q, qd), instead of the quasi-static "
            "model (2): for arms whose inertia matters (a warning says so when a mode of model "
            "(2) is > 3 % from the full model's).");
DEFINE_int32(sensitivity_refresh, kDefaults.sensitivity_refresh,
             "Damping stage: samples between evaluations of the rate's state Jacobian (held "
             "in between; the fit's residuals stay exact); 0: exact RK4 sensitivities.");
DEFINE_string(integrator, kDefaults.integrator.c_str(),
              "Full model's damping fit (--full_dynamics): auto (RK4 or the L-stable SDIRK2, "
              "whichever costs fewer rate evaluations for the arm's modes; identify.h), rk4 or "
              "sdirk2. Model (2) always uses RK4.");
DEFINE_int32(substeps, kDefaults.substeps,
             "Steps per sample interval of the damping fit, >= 1 (with --integrator=auto: RK4 "
             "steps); 0: chosen from the modes at the start values (RK4: h |lambda| <= 1/4 for "
             "the fastest eigenvalue, 1 on the paper's arm at 100 Hz with model (2)).");
DEFINE_double(transient_time_constants, kDefaults.transient_time_constants,
              "Damping fit: each window ends at most this many of the slowest time constants "
              "D_ii / K_ii after its last input change (0.3 % of the information about D lies "
              "beyond 5); 0: no such cut.");
DEFINE_double(rank_tolerance, kDefaults.rank_tolerance,
              "Relative singular value under which a parameter is reported not identifiable.");
DEFINE_int32(threads, kDefaults.threads, "Ceres threads.");
DEFINE_double(prior_sd, kDefaults.prior_sd,
              "Log-normal prior on every identified parameter at its initial value, with this "
              "standard deviation of ln(value) (~ relative; e.g. 0.3), for those without an "
              "entry in the model file's identification.priors; 0: none; < 0 (default): the "
              "model file's identification.priors.default_sd, else none.");
DEFINE_bool(consistency_check, kDefaults.consistency_check,
            "Refit each log alone (one log: each half, cut at an input change) and warn about "
            "every parameter whose estimates disagree beyond 3 combined standard errors "
            "(about doubles the run time).");
DEFINE_bool(verbose, kDefaults.verbose,
            "Also print Ceres' per-iteration progress (stdout) and its own warnings (stderr). "
            "Default: one progress line per stage and the warnings on stderr.");
DEFINE_double(max_gap, kDefaults.max_gap,
              "Largest accepted interval between log samples [s] (a longer hole, e.g. dropped "
              "motion-capture frames, is an error); 0: no limit.");

namespace softdob {
namespace {

// One line on stderr for the stage just finished (the last of result.stages).
void PrintStageProgress(const IdentificationResult& result) {
  const StageReport& s = result.stages.back();
  std::cerr << "softdob_identify: " << s.name << ": " << s.residuals << " residuals, rms ";
  if (std::isfinite(s.rms_before)) {
    std::cerr << s.rms_before;
  } else {
    std::cerr << "(the initial model's transients diverge)";
  }
  std::cerr << " -> " << s.rms_after << (s.name == "statics" ? " N" : " m")
            << ", " << s.iterations << " iterations (" << (s.converged ? "converged" : s.termination)
            << "), " << s.seconds << " s";
  if (s.substeps > 0) {
    std::cerr << ", " << s.substeps << (s.integrator == "sdirk2" ? " SDIRK2" : " RK4")
              << " substep(s)";
  }
  std::cerr << "\n";
}

int Run() {
  // Ceres' LOG(WARNING)s (e.g. a non-finite residual block's table, which the residuals
  // never return now: identification/internal/residuals.h) only with --verbose.
  FLAGS_minloglevel = FLAGS_verbose ? google::GLOG_INFO : google::GLOG_ERROR;
  if (FLAGS_model.empty()) throw InputError("", 0, "--model", "required");
  if (FLAGS_logs.empty()) throw InputError("", 0, "--logs", "required");
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "required");
  const Model initial = ReadModelFile(FLAGS_model);
  IdentifySettings settings;
  settings.stiffness = FLAGS_stiffness;
  settings.actuation = FLAGS_actuation;
  settings.rest_threshold = FLAGS_rest_threshold;
  settings.rest_dwell = FLAGS_rest_dwell;
  settings.loss = FLAGS_loss;
  settings.loss_scale = FLAGS_loss_scale;
  settings.transients = FLAGS_transients;
  settings.transient_window = FLAGS_transient_window;
  settings.shooting_interval = FLAGS_shooting_interval;
  settings.full_dynamics = FLAGS_full_dynamics;
  settings.sensitivity_refresh = FLAGS_sensitivity_refresh;
  settings.integrator = FLAGS_integrator;
  settings.substeps = FLAGS_substeps;
  settings.transient_time_constants = FLAGS_transient_time_constants;
  settings.rank_tolerance = FLAGS_rank_tolerance;
  settings.threads = FLAGS_threads;
  settings.prior_sd = FLAGS_prior_sd;
  settings.consistency_check = FLAGS_consistency_check;
  settings.verbose = FLAGS_verbose;
  settings.max_gap = FLAGS_max_gap;
  const IdentificationOptions options = IdentificationOptionsFromSettings(settings, FLAGS_model);
  EnsureWritableDir(FLAGS_out);
  std::vector<IdentLog> logs;
  for (const auto& path : SplitCommaList(FLAGS_logs)) {
    logs.push_back(ReadIdentLog(path, initial.nq(), initial.nu(), 10, FLAGS_max_gap));
  }
  if (logs.empty()) throw InputError("", 0, "--logs", "no log file given");
  IdentificationResult result = IdentifyStatics(initial, logs, options);
  PrintStageProgress(result);
  if (options.transients) {
    IdentifyDamping(logs, options, &result);
    if (result.stages.size() > 1) PrintStageProgress(result);
  }
  if (FLAGS_consistency_check) {
    CheckConsistency(initial, logs, options, &result);
    int flagged = 0;
    for (const auto& p : result.parameters) flagged += p.inconsistent;
    std::cerr << "softdob_identify: consistency: " << result.consistency_groups << ": "
              << flagged << " parameter(s) flagged, " << result.consistency_seconds << " s\n";
  }
  WriteModelFile(FLAGS_out + "/model.yaml", result.model);
  WriteFileAtomic(FLAGS_out + "/summary.json", FormatSummaryJson(result, options));
  for (const auto& w : result.warnings) std::cerr << "warning: " << w << "\n";
  for (const auto& p : result.parameters) {
    // The sandwich standard error first where there is one (identify.h 3b: on new logs of
    // the soft MuJoCo arm it is the spread of the estimates, where the classic one
    // under-reports the dampings ~4x; docs/identification.md), else the classic one.
    if (std::isfinite(p.std_error_sandwich)) {
      std::cout << p.name << " = " << p.value << " +- " << p.std_error_sandwich << " " << p.unit
                << " (sandwich; classic +- " << p.std_error << ")";
    } else {
      std::cout << p.name << " = " << p.value << " +- " << p.std_error << " " << p.unit
                << " (classic; no sandwich)";
    }
    if (p.inconsistent) std::cout << "  (INCONSISTENT between the groups)";
    if (p.prior_sd > 0) std::cout << "  (prior " << p.prior_value << ", sd of ln " << p.prior_sd << ")";
    if (!p.identifiable) {
      std::cout << (p.prior_sd > 0 ? "  (NOT IDENTIFIABLE from the logs: the prior's value)"
                                   : "  (NOT IDENTIFIABLE)");
    }
    std::cout << "\n";
  }
  for (const auto& s : result.stages) {
    std::cout << s.name << ": rms " << s.rms_before << " -> " << s.rms_after << ", "
              << s.iterations << " iterations, " << s.seconds << " s";
    if (s.substeps > 0) {
      std::cout << ", " << s.substeps << (s.integrator == "sdirk2" ? " SDIRK2" : " RK4")
                << " substep(s)";
    }
    std::cout << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_identify",
      "identifies stiffness K [N/m], actuation (moment slope [N m/Pa] or chamber gains "
      "[1]) and damping D [N s/m] from contact-free logs.\n"
      "  softdob_identify --model=INIT.yaml --logs=a.csv,b.csv --out=DIR\n"
      "Logs: CSV with t [s], q0.. [m], u0.. [N m (paired torques) or Pa (chambers)]; the "
      "inputs must hold still long enough for the arm to come to rest (statics), and the "
      "transitions give the damping. Writes DIR/model.yaml and DIR/summary.json. Exit 2 on "
      "bad input.",
      [] {
        try {
          return softdob::Run();
        } catch (const YAML::Exception& e) {
          throw softdob::InputError(FLAGS_model, 0, "", e.what());
        }
      });
}
