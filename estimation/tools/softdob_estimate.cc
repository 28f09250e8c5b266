// softdob_estimate: the online estimator (estimation/estimator.h) over a logged run: a
// disturbance observer (paper eq. 11, 12, 14 or a tuned schedule of eq. 3), the Cartesian
// force at body points and, with --calibration_log or --covariance, the covariance of the
// estimate, contact detection and localisation.
//
//   softdob_estimate --model=data/models/paper_simulation.yaml --log=out/sim1/log.csv
//       --observer=variable --out=out/est1 [--point=2:0.5] [--calibration_log=FREE.csv]
//
// Writes OUT/estimate.csv, OUT/summary.json, OUT/events.csv (with detection),
// OUT/covariance.json (with --calibration_log) and, with gnuplot, OUT/estimate.png in the
// layout of the paper's Fig. 4. Exit 0 on success, 2 on bad input (message on stderr).

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "estimation/estimator.h"
#include "estimation/estimator_io.h"
#include "estimation/gains_io.h"
#include "estimation/internal/estimate_report.h"
#include "learning/errors.h"
#include "learning/gp_io.h"
#include "problems/errors.h"
#include "problems/internal/gnuplot.h"
#include "problems/internal/tool_main.h"
#include "problems/model_io.h"
#include "problems/motion_log.h"

DEFINE_string(model, "", "Model file (YAML, SI units; see problems/model_io.h). Required.");
DEFINE_string(log, "",
              "Log CSV with columns t [s], q0.. [m] (nq of the model), u0.. (nu of the model: "
              "N m for paired torques, Pa for chambers); optional ground truth tau_ext0.. [N], "
              "f_ext0..2 [N], p_ext0..2 [m] (softdob_simulate's log.csv). t strictly "
              "increasing; any sample interval. Required.");
DEFINE_string(observer, "constant",
              "constant: eq. (11), gamma = gamma0; variable: eq. (12), third-order filter of q "
              "with pole p and gamma = gamma0 / (2 (1 + ||weight * eta3||^2)); learned: eq. (14) "
              "(sign corrected, tau_hat = gamma0 D (q - qhat)) with Psi_hat from --gp, "
              "constant gain gamma0 (the paper's arm: 0.5); momentum: the full-dynamics "
              "generalised-momentum observer on model (1) (needs the segment masses; qd from a "
              "filtered derivative of q, --velocity_bandwidth), gain gamma0, + Psi_hat with --gp. "
              "Use momentum when softdob_identify warns that inertia matters.");
DEFINE_string(gp, "",
              "GP model file of Psi_hat (softdob_learn_psi's gp.yaml), with --observer=learned or "
              "--gains.");
DEFINE_string(gp_input, "q",
              "--observer=learned: GP input, q, qu ([q; gp_u_scale u]) or u (gp_u_scale u). Default: "
              "the one gp.yaml records (a different one given here is refused).");
DEFINE_double(gp_u_scale, 1e-5,
              "Scale of u in the GP input (qu, u). Default: the one gp.yaml records (a different "
              "one given here is refused).");
DEFINE_bool(gp_gate, true,
            "Apply Psi_hat in proportion to the GP's certainty 1 - var / sigma_f^2 (learned_observer.h): "
            "the nominal observer far from the training data. false: the paper's Psi_hat = GP mean.");
DEFINE_double(gp_gate_lower, 0.05, "Certainty at or below which Psi_hat = 0 (--gp_gate).");
DEFINE_double(gp_gate_upper, 0.5, "Certainty at or above which Psi_hat = the GP mean (--gp_gate).");
DEFINE_string(gains, "",
              "Gains file (YAML, estimation/gains_io.h; softdob_tune writes it): the gain-schedule "
              "observer of eq. (3) with those gains. Overrides --observer, --gamma0, --p, --weight; "
              "with --gp the learned correction Psi_hat of eq. (14) is added to it.");
DEFINE_double(max_gap, 1.0,
              "Largest accepted interval between log samples [s] (a longer hole, e.g. dropped "
              "motion-capture frames, is an error naming the line); 0: no limit. The observer "
              "itself is exact for any interval.");
DEFINE_double(gamma0, 10.0, "gamma0 [1/s], > 0 (paper: 10).");
DEFINE_double(p, 10.0, "Pole p of the eq. (12) filter [1/s], > 0 (paper: 10).");
DEFINE_double(weight, 10.0, "Desensitisation weight w of eq. (12) [s^2/m], >= 0 (paper: 10).");
DEFINE_double(velocity_bandwidth, 50.0,
              "--observer=momentum: bandwidth w [rad/s] of the filtered derivative "
              "s w^2 / (s^2 + 2 zeta w s + w^2) that gives qd from q (delay 2 zeta / w; keep w well "
              "below the Nyquist rate pi / dt).");
DEFINE_double(velocity_zeta, 1.0, "--observer=momentum: damping ratio zeta of that filter.");
DEFINE_string(hold, "foh",
              "Inputs between samples: foh (linear, default) or zoh (held at the new sample).");
DEFINE_string(point, "",
              "Contact point SEG:S for the Cartesian map f = pinv(Jc^T) tau_hat: segment SEG in "
              "1..n (base to tip), fraction S in [0, 1] along it. Default: each segment tip.");
DEFINE_string(pinv, "truncated", "Pseudo-inverse of Jc^T: truncated or damped.");
DEFINE_double(pinv_tol, 1e-2, "truncated: relative singular-value cut-off, in (0, 1).");
DEFINE_double(pinv_damping, 1e-3, "damped: lambda (dimensionless, like Jc [m/m]), >= 0.");
DEFINE_string(calibration_log, "",
              "Contact-free log (same columns as --log) for the covariance of tau_hat: run "
              "through the same observer, it gives Theorem 3's noise term gamma W / 2 [N^2], "
              "the GP's variance (learned observer) and the model-error term [N^2]; written to "
              "OUT/covariance.json. Enables detection, covariance columns and events.csv.");
DEFINE_string(covariance, "",
              "Covariance model (JSON, OUT/covariance.json of an earlier run: gamma [1/s], "
              "noise_intensity W [N^2 s], model_error [N^2], use_gp_variance, gp_variance_scale in [0, 1]). Alternative to "
              "--calibration_log.");
DEFINE_double(false_alarm_rate, 0.01,
              "Detector: per-sample probability (in (0, 0.5), dimensionless) that a "
              "contact-free sample exceeds the ON threshold chi2_{1-rate}(nq). NOT the rate "
              "of declared events (the estimate is time-correlated; see contact_detector.h).");
DEFINE_double(release_rate, 0.5,
              "Detector hysteresis: OFF threshold chi2_{1-release_rate}(nq), release_rate in "
              "[false_alarm_rate, 1) (dimensionless; 0.5: the median).");
DEFINE_double(min_duration, 0.2, "Detector: seconds above OFF before a contact is declared [s], >= 0.");
DEFINE_double(min_off_duration, 0.5, "Detector: seconds below OFF before a contact ends [s], >= 0.");
DEFINE_double(calibration_settle, -1.0,
              "Covariance calibration: seconds skipped at the start of the calibration log and "
              "after each change of u before a hold window [s]; <= 0: 5 / gamma.");
DEFINE_bool(calibration_motion, true,
            "Covariance calibration: fit the motion term (the covariance grows with the filtered "
            "speed and acceleration of q; estimate_covariance.h). The calibration log must then "
            "hold contact-free steps and ramps (>= 20 / gamma0 s of motion) besides its holds; "
            "false: holds only, a covariance that holds at rest.");
DEFINE_double(calibration_u_tolerance, 1.0,
              "Covariance calibration: largest change of u within a hold [units of u: N m or Pa], >= 0.");
DEFINE_bool(localise, true,
            "With detection: localise each event (segment, fraction, force) by Ceres, "
            "min ||L^-1 (Jc(q; i, s)^T f - tau)|| (localisation.h).");
DEFINE_bool(localise_with_model_error, false,
            "With detection: localise with the contact part's noise covariance plus twice the "
            "calibrated model-error term (the bias at the baseline's and the peak's postures); "
            "false: the noise alone.");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_bool(plots, true, "Write PNG plots when gnuplot is installed.");
DEFINE_int32(progress_rows, 20000,
             "Print a progress line every this many rows on stderr (logs longer than it).");

namespace softdob {
namespace {

template <typename T>
T ParseChoice(const std::string& flag, const std::string& value,
              const std::vector<std::pair<std::string, T>>& choices) {
  std::string names;
  for (const auto& [name, v] : choices) {
    if (value == name) return v;
    names += (names.empty() ? "" : " or ") + name;
  }
  throw InputError("", 0, flag, "expected " + names + ", got '" + value + "'");
}

// The estimator's options from the flags and the GP and gains files they name.
EstimatorOptions OptionsFromFlags(const Model& model) {
  EstimatorOptions o;
  o.observer = ParseChoice<ObserverKind>("--observer", FLAGS_observer,
                                         {{"constant", ObserverKind::kConstant},
                                          {"variable", ObserverKind::kVariable},
                                          {"learned", ObserverKind::kLearned},
                                          {"momentum", ObserverKind::kMomentum}});
  if (o.observer == ObserverKind::kLearned && FLAGS_gp.empty()) {
    throw InputError("", 0, "--gp", "--observer=learned needs a GP file (--gp=FILE)");
  }
  if (!FLAGS_gp.empty() && FLAGS_gains.empty() && o.observer != ObserverKind::kLearned &&
      o.observer != ObserverKind::kMomentum) {
    throw InputError("", 0, "--gp", "a GP file needs --observer=learned, --observer=momentum or --gains");
  }
  if (!FLAGS_gains.empty() && o.observer == ObserverKind::kMomentum) {
    throw InputError("", 0, "--gains", "a gains file is for the observers of eq. (3), not --observer=momentum");
  }
  if (!FLAGS_gains.empty()) {
    o.observer = ObserverKind::kSchedule;
    o.schedule = ReadGainsFile(FLAGS_gains);
  }
  o.gamma0 = FLAGS_gamma0;
  o.pole = FLAGS_p;
  o.velocity_filter = {FLAGS_velocity_bandwidth, FLAGS_velocity_zeta};
  o.weight = FLAGS_weight;
  o.gp_inputs.input = ParseGpInput(FLAGS_gp_input);
  o.gp_inputs.u_scale = FLAGS_gp_u_scale;
  o.gp_inputs.gate = FLAGS_gp_gate;
  o.gp_inputs.gate_lower = FLAGS_gp_gate_lower;
  o.gp_inputs.gate_upper = FLAGS_gp_gate_upper;
  o.observer_options.hold = ParseChoice<SampleHold>(
      "--hold", FLAGS_hold, {{"foh", SampleHold::kFirstOrder}, {"zoh", SampleHold::kZeroOrder}});
  o.map.method = ParseChoice<CartesianMapOptions::Method>(
      "--pinv", FLAGS_pinv, {{"truncated", CartesianMapOptions::Method::kTruncated},
                             {"damped", CartesianMapOptions::Method::kDamped}});
  o.map.rel_tol = FLAGS_pinv_tol;
  o.map.damping = FLAGS_pinv_damping;
  o.detector.false_alarm_rate = FLAGS_false_alarm_rate;
  o.detector.release_rate = FLAGS_release_rate;
  o.detector.min_duration = FLAGS_min_duration;
  o.detector.min_off_duration = FLAGS_min_off_duration;
  o.localise = FLAGS_localise;
  o.localise_with_model_error = FLAGS_localise_with_model_error;
  if (!FLAGS_point.empty()) {
    o.points = {ParseBodyPoint(FLAGS_point, model.num_segments(), "--point")};
  }
  if (!FLAGS_gp.empty()) {
    // gp.yaml's input record (issue 19) sets --gp_input and --gp_u_scale unless they are
    // given, and a given one that differs is refused.
    learning::GpInputRecord record;
    try {
      o.gp = std::make_shared<learning::MultiOutputGp>(learning::LoadGp(FLAGS_gp, -1, model.nq(), &record));
    } catch (const learning::DataError& e) {
      throw InputError(FLAGS_gp, 0, "--gp", e.what());
    }
    ApplyGpInputRecord(record, FLAGS_gp, model.nq(), model.nu(),
                       !gflags::GetCommandLineFlagInfoOrDie("gp_input").is_default,
                       !gflags::GetCommandLineFlagInfoOrDie("gp_u_scale").is_default, &o.gp_inputs);
    if (!record.recorded()) {
      LOG(WARNING) << FLAGS_gp << ": no input record (a file from before issue 19): using --gp_input="
                   << GpInputName(o.gp_inputs.input) << " and --gp_u_scale=" << o.gp_inputs.u_scale;
    }
    const int p = o.gp_inputs.InputDim(model.nq(), model.nu());
    if (o.gp->input_dim() != p) {
      throw InputError(FLAGS_gp, 0, "input_dim",
                       "model saved for input dimension " + std::to_string(o.gp->input_dim()) +
                           ", expected " + std::to_string(p) + " for --gp_input=" + GpInputName(o.gp_inputs.input));
    }
  }
  if (std::string e = o.Validate(model); !e.empty()) throw InputError("", 0, "flags", e);
  return o;
}

MotionLog ReadLog(const std::string& path, const Model& model) {
  MotionLogOptions lo;
  lo.max_gap = FLAGS_max_gap;
  lo.model_name = model.name;
  return ReadMotionLog(path, model.nq(), model.nu(), lo);
}

// --calibration_log: calibrates the covariance on it through the same observer and writes
// covariance.json; --covariance: reads it. Returns summary.json's calibration block.
nlohmann::json SetCovariance(const Model& model, const std::filesystem::path& out,
                             EstimatorOptions* o) {
  if (!FLAGS_covariance.empty()) o->covariance = ReadCovarianceFile(FLAGS_covariance, model.nq());
  if (FLAGS_calibration_log.empty()) return nullptr;
  CovarianceCalibrationOptions co;
  co.settle_time = co.hold_settle_time = FLAGS_calibration_settle;
  co.u_tolerance = FLAGS_calibration_u_tolerance;
  co.motion_term = FLAGS_calibration_motion;
  if (std::string e; !co.IsValid(&e)) throw InputError("", 0, "--calibration_*", e);
  const MotionLog cal = ReadLog(FLAGS_calibration_log, model);
  CovarianceCalibration c;
  int64_t rejected = 0;
  try {
    c = CalibrateEstimatorCovariance(model, *o, cal.t, cal.q, cal.u, co, &rejected);
  } catch (const InputError& e) {
    throw InputError(FLAGS_calibration_log, 0, "--calibration_log", e.what());
  }
  LOG_IF(WARNING, rejected > 0) << FLAGS_calibration_log << ": " << rejected
                                << " samples rejected by the observer (estimate held)";
  if (std::string e; !c.model.IsValid(&e)) {
    throw InputError(FLAGS_calibration_log, 0, "--calibration_log",
                     "the calibrated covariance is unusable (" + e +
                         "): is the log noise-free or too short?");
  }
  o->covariance = c.model;
  WriteFileAtomic((out / "covariance.json").string(), FormatCovarianceJson(c.model));
  return CalibrationJson(c, FLAGS_calibration_log);
}

// Runs the estimator over the log: estimate.csv's rows, tau_hat per row, samples above ON.
int64_t RunOverLog(const MotionLog& log, const EstimateCsvLayout& layout, Estimator* est,
                   Eigen::MatrixXd* table, Eigen::MatrixXd* tau_hat) {
  const int rows = log.rows();
  int64_t above_on = 0;
  table->resize(rows, layout.columns().size());
  tau_hat->resize(rows, est->model().nq());
  Eigen::Matrix<double, 1, Eigen::Dynamic> row(layout.columns().size());
  Eigen::VectorXd qk, uk;
  for (int k = 0; k < rows; ++k) {
    qk = log.q.row(k).transpose();
    uk = log.u.row(k).transpose();
    const EstimatorOutput& out = est->Update(log.t[k], qk, uk);
    LOG_IF(WARNING, out.status != UpdateStatus::kOk)
        << FLAGS_log << ":" << log.table.lines[k] << ": sample rejected ("
        << UpdateStatusName(out.status) << "); the estimate is held";
    layout.Fill(out, row.data());
    table->row(k) = row;
    tau_hat->row(k) = out.estimate->tau_hat.transpose();
    above_on += out.detection.above_on;
    if (rows > FLAGS_progress_rows && FLAGS_progress_rows > 0 && (k + 1) % FLAGS_progress_rows == 0) {
      std::cerr << "softdob_estimate: " << k + 1 << " / " << rows << " rows\n";
    }
  }
  return above_on;
}

int Run() {
  const auto start = std::chrono::steady_clock::now();
  for (const auto& [flag, value] : {std::pair{"--model", FLAGS_model}, {"--log", FLAGS_log},
                                    {"--out", FLAGS_out}}) {
    if (value.empty()) throw InputError("", 0, flag, std::string("required (") + flag + "=...)");
  }
  if (!FLAGS_calibration_log.empty() && !FLAGS_covariance.empty()) {
    throw InputError("", 0, "--calibration_log/--covariance", "give one of them, not both");
  }
  EnsureWritableDir(FLAGS_out);  // fail before any work when the output cannot be written
  const std::filesystem::path out(FLAGS_out);
  const Model model = ReadModelFile(FLAGS_model);
  if (const std::string e = ValidateModel(model); !e.empty()) throw InputError(FLAGS_model, 0, "", e);
  EstimatorOptions options = OptionsFromFlags(model);
  const MotionLog log = ReadLog(FLAGS_log, model);
  const nlohmann::json calibration = SetCovariance(model, out, &options);

  Estimator est(model, options);
  const EstimateCsvLayout layout(est);
  Eigen::MatrixXd table, tau_hat;
  const int64_t above_on = RunOverLog(log, layout, &est, &table, &tau_hat);
  est.Finish();
  WriteCsv((out / "estimate.csv").string(), layout.columns(), table);
  if (est.detector()) {
    WriteCsv((out / "events.csv").string(), EventTableColumns(options.localise),
             EventTable(est.events(), options.localise));
  }

  EstimateRunInfo info{FLAGS_model, FLAGS_log, FLAGS_gains.empty() ? FLAGS_observer : "gains",
                       FLAGS_gains, FLAGS_gp, FLAGS_gp_input, FLAGS_hold, FLAGS_covariance,
                       FLAGS_gamma0, FLAGS_p, FLAGS_weight};
  nlohmann::json j = EstimateSummaryJson(info, est, log, layout, table, tau_hat, above_on);
  if (!calibration.is_null()) j["detection"]["calibration"] = calibration;
  j["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");

  bool plotted = false;
  if (FLAGS_plots && GnuplotAvailable()) {
    const EstimatePlot p{out, std::filesystem::absolute(FLAGS_log).string(), model.nq(), model.nu(),
                         log.HasColumns("tau_ext", model.nq()), options.points.size() == 1,
                         log.HasColumns("f_ext", 3), layout.first_force_column()};
    plotted = RunGnuplot((out / "estimate.png").string(), EstimatePlotScript(p, est.events()));
  }
  std::cout << "softdob_estimate: " << log.rows() << " rows, " << est.rejected_samples()
            << " rejected; wrote " << (out / "estimate.csv").string() << ", summary.json"
            << (est.detector() ? ", events.csv (" + std::to_string(est.events().size()) + " events)" : "")
            << (!FLAGS_calibration_log.empty() ? ", covariance.json" : "")
            << (plotted ? ", estimate.png" : " (no plot)") << "\n";
  return 0;
}

}  // namespace
}  // namespace softdob

int main(int argc, char** argv) {
  return softdob::RunTool(
      argc, argv, "softdob_estimate",
      "Estimate external forces on a PCC soft robot from a log of q and u with the nominal\n"
      "disturbance observers of Della Santina et al. 2020 (eq. 11: constant gain; eq. 12:\n"
      "variable gain), and map them to Cartesian forces at a body point.\n"
      "  softdob_estimate --model=M.yaml --log=log.csv --observer=constant|variable|learned\n"
      "      [--gamma0=10 --p=10 --weight=10] [--gp=gp.yaml --gp_input=q|qu|u]\n"
      "      [--point=SEG:S] --out=DIR\n"
      "      [--calibration_log=CONTACT_FREE.csv | --covariance=covariance.json]\n"
      "      [--false_alarm_rate=0.01 --min_duration=0.2 --min_off_duration=0.5]\n"
      "Writes DIR/estimate.csv (t [s], tau_hat [N], f_hat [N], residual [N], rank, qhat [m],\n"
      "gamma [1/s], correction, status; with detection also tau_hat_var [N^2], f_cov_* [N^2],\n"
      "statistic, above_on, in_contact), DIR/summary.json (steady-state error, peak error\n"
      "before contact, RMSE [N] when the log has tau_ext; detection settings and events),\n"
      "DIR/events.csv (contact events: times [s], peak statistic, peak ||tau_hat|| [N], the\n"
      "localised segment, fraction, point [m], force [N], chi2, residual [N], ambiguity),\n"
      "DIR/covariance.json (with --calibration_log) and DIR/estimate.png (gnuplot).\n"
      "Exit status: 0 success, 2 bad input.",
      softdob::Run);
}
