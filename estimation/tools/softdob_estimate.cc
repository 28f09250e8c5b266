// softdob_estimate: runs a nominal disturbance observer (paper eq. 11 or 12, the general
// class of eq. 3) over a logged run and maps the estimate to Cartesian forces.
//
//   softdob_estimate --model=data/models/paper_simulation.yaml --log=out/sim1/log.csv
//       --observer=variable --out=out/est1 [--gamma0=10 --p=10 --weight=10] [--point=2:0.5]
//
// Writes OUT/estimate.csv, OUT/summary.json and, with gnuplot, OUT/estimate.png in the
// layout of the paper's Fig. 4 (q over time; tau_hat solid against tau_ext dashed when the
// log has ground truth; f_hat against f_ext with --point). Exit 0 on success, 2 on bad
// input (message on stderr).
//
// Contact detection (issue 8), with --calibration_log=CONTACT_FREE.csv or
// --covariance=covariance.json: the predicted covariance of tau_hat (estimate_covariance.h)
// is estimated from the contact-free calibration log run through the same observer (and
// written to OUT/covariance.json), or read from a file written so earlier; estimate.csv then
// carries the covariance beside each estimate (tau_hat_var*, f_cov_*), the detector's
// statistic and flags (contact_detector.h), OUT/events.csv lists the contact events with
// the localised point and force (localisation.h), and the plot shades the events.

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "estimation/cartesian_force.h"
#include "estimation/contact_detector.h"
#include "estimation/disturbance_observer.h"
#include "estimation/estimate_covariance.h"
#include "estimation/estimate_metrics.h"
#include "estimation/gains_io.h"
#include "estimation/learned_observer.h"
#include "estimation/localisation.h"
#include "learning/errors.h"
#include "learning/gp_io.h"
#include "problems/csv_table.h"
#include "problems/errors.h"
#include "problems/internal/tool_main.h"
#include "problems/internal/gnuplot.h"
#include "problems/model_io.h"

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
              "constant gain gamma0 (the paper's arm: 0.5).");
DEFINE_string(gp, "",
              "GP model file of Psi_hat (softdob_learn_psi's gp.yaml), with --observer=learned or "
              "--gains.");
DEFINE_string(gp_input, "q", "--observer=learned: GP input, q, qu ([q; gp_u_scale u]) or u (gp_u_scale u).");
DEFINE_double(gp_u_scale, 1e-5, "--observer=learned with --gp_input=qu: scale of u in the GP input.");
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
DEFINE_double(calibration_u_tolerance, 1.0,
              "Covariance calibration: largest change of u within a hold [units of u: N m or Pa], >= 0.");
DEFINE_bool(localise, true,
            "With detection: localise each event (segment, fraction, force) by Ceres, "
            "min ||L^-1 (Jc(q; i, s)^T f - tau)|| (localisation.h).");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_bool(plots, true, "Write PNG plots when gnuplot is installed.");
DEFINE_int32(progress_rows, 20000,
             "Print a progress line every this many rows on stderr (logs longer than it).");

namespace softdob {
namespace {

struct PointSpec {
  bool given = false;
  int segment = 0;  // 0-based
  double s = 1.0;
};

PointSpec ParsePoint(const std::string& text, int num_segments) {
  PointSpec p;
  if (text.empty()) return p;
  const size_t colon = text.find(':');
  auto bad = [&](const std::string& why) {
    return InputError("", 0, "--point", "expected SEG:S with SEG in 1.." +
                                            std::to_string(num_segments) +
                                            " and S in [0, 1], got '" + text + "': " + why);
  };
  if (colon == std::string::npos) throw bad("no ':'");
  try {
    size_t used = 0;
    const std::string seg = text.substr(0, colon), s = text.substr(colon + 1);
    const int segment = std::stoi(seg, &used);
    if (used != seg.size()) throw bad("SEG is not an integer");
    const double frac = std::stod(s, &used);
    if (used != s.size()) throw bad("S is not a number");
    if (segment < 1 || segment > num_segments) throw bad("SEG out of range");
    if (!(frac >= 0.0 && frac <= 1.0)) throw bad("S out of range");
    p.given = true;
    p.segment = segment - 1;
    p.s = frac;
  } catch (const std::invalid_argument&) {
    throw bad("not a number");
  } catch (const std::out_of_range&) {
    throw bad("out of range");
  }
  return p;
}

std::vector<double> ToVector(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

std::string PlotScript(const std::filesystem::path& out, const std::string& log_path, int nq,
                       int nu, bool truth, bool point, bool f_truth, int f_col,
                       int f_truth_col, const std::vector<ContactEvent>& events) {
  const std::string est = (out / "estimate.csv").string();
  const int panels = point ? 3 : 2;
  std::ostringstream s;
  s << GnuplotHeader((out / "estimate.png").string(), 1000, 330 * panels);
  s << "set multiplot layout " << panels << ",1\nset xlabel 't [s]'\nset key outside right\n"
    << "set lmargin 10\nset rmargin 22\nset termoption noenhanced\n";
  // Detected contact events (issue 8): shaded from start to end, labelled at detection.
  for (size_t i = 0; i < events.size(); ++i) {
    s << "set object " << i + 1 << " rect from " << events[i].t_start << ", graph 0 to "
      << events[i].t_end << ", graph 1 fc rgb '#ffe0b0' fs solid 0.5 noborder behind\n"
      << "set arrow " << i + 1 << " from " << events[i].t_detect << ", graph 0 to "
      << events[i].t_detect << ", graph 1 nohead lc rgb '#c06000' dt 3\n";
  }
  // (a) q over time (Fig. 4a, d)
  s << "set title 'configuration q" << (events.empty() ? "" : " (shaded: detected contacts)")
    << "'\nset ylabel 'q [m]'\nplot ";
  for (int a = 0; a < nq; ++a) {
    s << (a ? ", " : "") << "'" << log_path << "' using 1:" << 2 + a << " with lines lw 2 lc "
      << a + 1 << " title 'q" << a << "'";
  }
  // (b) tau_hat solid, tau_ext dashed (Fig. 4b, c, e, f)
  s << "\nset title 'estimated tau_hat (solid) vs true tau_ext (dashed)'\nset ylabel 'tau [N]'\nplot ";
  for (int a = 0; a < nq; ++a) {
    s << (a ? ", " : "") << "'" << est << "' using 1:" << 2 + a << " with lines lw 2 lc " << a + 1
      << " title 'tau_hat" << a << "'";
  }
  if (truth) {
    for (int a = 0; a < nq; ++a) {
      s << ", '" << log_path << "' using 1:" << 2 + nq + nu + a << " with lines lw 2 dt 2 lc "
        << a + 1 << " notitle";
    }
  }
  s << "\n";
  if (point) {
    s << "set title 'Cartesian force at the contact point (solid), true (dashed)'\n"
         "set ylabel 'f [N]'\nplot ";
    const char* axes = "xyz";
    for (int c = 0; c < 3; ++c) {
      s << (c ? ", " : "") << "'" << est << "' using 1:" << f_col + c << " with lines lw 2 lc "
        << c + 1 << " title 'f_" << axes[c] << "'";
    }
    if (f_truth) {
      for (int c = 0; c < 3; ++c) {
        s << ", '" << log_path << "' using 1:" << f_truth_col + c << " with lines lw 2 dt 2 lc "
          << c + 1 << " notitle";
      }
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    rows.push_back(ToVector(m.row(r).transpose()));
  }
  return rows;
}

nlohmann::json CovarianceJson(const TauCovarianceModel& m) {
  return {{"gamma_per_s", m.gamma},
          {"noise_intensity_N2s", MatrixJson(m.noise_intensity)},
          {"model_error_N2", MatrixJson(m.model_error)},
          {"use_gp_variance", m.use_gp_variance},
          {"gp_variance_scale", m.gp_variance_scale}};
}

Eigen::MatrixXd JsonMatrix(const nlohmann::json& j, int n, const std::string& file,
                           const std::string& field) {
  if (!j.is_array() || static_cast<int>(j.size()) != n) {
    throw InputError(file, 0, field, "expected " + std::to_string(n) + " rows");
  }
  Eigen::MatrixXd m(n, n);
  for (int r = 0; r < n; ++r) {
    if (!j[r].is_array() || static_cast<int>(j[r].size()) != n) {
      throw InputError(file, 0, field + "[" + std::to_string(r) + "]",
                       "expected " + std::to_string(n) + " numbers, got " +
                           std::to_string(j[r].is_array() ? j[r].size() : 0));
    }
    for (int c = 0; c < n; ++c) {
      if (!j[r][c].is_number()) {
        throw InputError(file, 0, field + "[" + std::to_string(r) + "][" + std::to_string(c) + "]",
                         "not a number");
      }
      m(r, c) = j[r][c].get<double>();
    }
  }
  return m;
}

TauCovarianceModel ReadCovarianceFile(const std::string& path, int nq) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the covariance file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, 0, "", "expected a JSON object");
  for (const char* key : {"gamma_per_s", "noise_intensity_N2s", "model_error_N2"}) {
    if (!j.contains(key)) throw InputError(path, 0, key, "missing");
  }
  if (!j["gamma_per_s"].is_number()) throw InputError(path, 0, "gamma_per_s", "not a number");
  TauCovarianceModel m;
  m.gamma = j["gamma_per_s"].get<double>();
  m.noise_intensity = JsonMatrix(j["noise_intensity_N2s"], nq, path, "noise_intensity_N2s");
  m.model_error = JsonMatrix(j["model_error_N2"], nq, path, "model_error_N2");
  if (j.contains("use_gp_variance")) {
    if (!j["use_gp_variance"].is_boolean()) throw InputError(path, 0, "use_gp_variance", "not a boolean");
    m.use_gp_variance = j["use_gp_variance"].get<bool>();
  }
  if (j.contains("gp_variance_scale")) {
    if (!j["gp_variance_scale"].is_number()) throw InputError(path, 0, "gp_variance_scale", "not a number");
    m.gp_variance_scale = j["gp_variance_scale"].get<double>();
  }
  if (std::string e; !m.IsValid(&e)) throw InputError(path, 0, "", e);
  return m;
}

// A log's t, q, u (checked against the model).
struct LogData {
  CsvTable table;
  Eigen::VectorXd t;
  Eigen::MatrixXd q, u;
};
LogData ReadLog(const std::string& path, const Model& model) {
  LogData d{ReadCsv(path, 1), {}, {}, {}};
  CheckStrictlyIncreasing(d.table, "t", FLAGS_max_gap, "--max_gap");
  const int nq = model.nq(), nu = model.nu();
  auto check_count = [&](const std::string& prefix, int expected) {
    const int got = d.table.CountColumns(prefix);
    if (got != expected) {
      throw InputError(path, 1, prefix + "0..",
                       "expected " + std::to_string(expected) + " columns (model " +
                           model.name + "), got " + std::to_string(got));
    }
  };
  check_count("q", nq);
  if (nu > 0) check_count("u", nu);
  d.t = d.table.Column("t");
  d.q = d.table.Columns("q");
  d.u = nu > 0 ? d.table.Columns("u") : Eigen::MatrixXd::Zero(d.table.rows(), 0);
  return d;
}

int Run() {
  const auto start = std::chrono::steady_clock::now();
  if (FLAGS_model.empty()) throw InputError("", 0, "--model", "a model file is required");
  if (FLAGS_log.empty()) throw InputError("", 0, "--log", "a log file is required");
  if (FLAGS_out.empty()) throw InputError("", 0, "--out", "an output folder is required");
  if (FLAGS_observer != "constant" && FLAGS_observer != "variable" &&
      FLAGS_observer != "learned") {
    throw InputError("", 0, "--observer",
                     "expected constant, variable or learned, got '" + FLAGS_observer + "'");
  }
  if (FLAGS_observer == "learned" && FLAGS_gp.empty()) {
    throw InputError("", 0, "--gp", "--observer=learned needs a GP file (--gp=FILE)");
  }
  GpInputOptions gp_inputs;
  gp_inputs.input = ParseGpInput(FLAGS_gp_input);
  gp_inputs.u_scale = FLAGS_gp_u_scale;
  ObserverOptions options;
  if (FLAGS_hold == "foh") {
    options.hold = SampleHold::kFirstOrder;
  } else if (FLAGS_hold == "zoh") {
    options.hold = SampleHold::kZeroOrder;
  } else {
    throw InputError("", 0, "--hold", "expected foh or zoh, got '" + FLAGS_hold + "'");
  }
  CartesianMapOptions map_options;
  if (FLAGS_pinv == "truncated") {
    map_options.method = CartesianMapOptions::Method::kTruncated;
  } else if (FLAGS_pinv == "damped") {
    map_options.method = CartesianMapOptions::Method::kDamped;
  } else {
    throw InputError("", 0, "--pinv", "expected truncated or damped, got '" + FLAGS_pinv + "'");
  }
  map_options.rel_tol = FLAGS_pinv_tol;
  map_options.damping = FLAGS_pinv_damping;
  if (std::string e; !map_options.IsValid(&e)) throw InputError("", 0, "--pinv_*", e);
  VariableGainParams vparams{FLAGS_gamma0, FLAGS_p, FLAGS_weight};
  if (!(FLAGS_gamma0 > 0) || !std::isfinite(FLAGS_gamma0)) {
    throw InputError("", 0, "--gamma0", "must be positive, got " + std::to_string(FLAGS_gamma0));
  }
  if (std::string e; FLAGS_observer == "variable" && !vparams.IsValid(&e)) {
    throw InputError("", 0, "--p/--weight", e);
  }
  if (!FLAGS_calibration_log.empty() && !FLAGS_covariance.empty()) {
    throw InputError("", 0, "--calibration_log/--covariance", "give one of them, not both");
  }
  const bool detect = !FLAGS_calibration_log.empty() || !FLAGS_covariance.empty();
  DetectorOptions det_options;
  det_options.false_alarm_rate = FLAGS_false_alarm_rate;
  det_options.release_rate = FLAGS_release_rate;
  det_options.min_duration = FLAGS_min_duration;
  det_options.min_off_duration = FLAGS_min_off_duration;
  if (std::string e; !det_options.IsValid(&e)) {
    throw InputError("", 0, "--false_alarm_rate/--release_rate/--min_duration/--min_off_duration", e);
  }
  CovarianceCalibrationOptions cal_options;
  cal_options.settle_time = FLAGS_calibration_settle;
  cal_options.hold_settle_time = FLAGS_calibration_settle;
  cal_options.u_tolerance = FLAGS_calibration_u_tolerance;
  if (std::string e; !cal_options.IsValid(&e)) throw InputError("", 0, "--calibration_*", e);
  // Fail before any work when the output cannot be written.
  EnsureWritableDir(FLAGS_out);
  const std::filesystem::path out(FLAGS_out);

  const Model model = ReadModelFile(FLAGS_model);
  if (const std::string e = ValidateModel(model); !e.empty()) {
    throw InputError(FLAGS_model, 0, "", e);
  }
  const int nq = model.nq(), nu = model.nu();
  const PointSpec point = ParsePoint(FLAGS_point, model.num_segments());

  if (!(FLAGS_max_gap >= 0)) throw InputError("", 0, "--max_gap", "must be >= 0 [s]");
  const LogData log = ReadLog(FLAGS_log, model);
  const CsvTable& table = log.table;
  const Eigen::VectorXd& t = log.t;
  const int rows = table.rows();
  auto optional_count = [&](const std::string& prefix, int expected) {
    const int got = table.CountColumns(prefix);
    if (got > 0 && got != expected) {
      throw InputError(FLAGS_log, 1, prefix + "0..",
                       "expected " + std::to_string(expected) + " columns (model " +
                           model.name + "), got " + std::to_string(got));
    }
    return got > 0;
  };
  const bool truth = optional_count("tau_ext", nq);
  const bool f_truth = optional_count("f_ext", 3);
  const Eigen::MatrixXd& q = log.q;
  const Eigen::MatrixXd& u = log.u;

  std::shared_ptr<learning::MultiOutputGp> gp;
  if (!FLAGS_gp.empty() && FLAGS_gains.empty() && FLAGS_observer != "learned") {
    throw InputError("", 0, "--gp", "a GP file needs --observer=learned or --gains");
  }
  if (!FLAGS_gp.empty()) {
    try {
      gp = std::make_shared<learning::MultiOutputGp>(
          learning::LoadGp(FLAGS_gp, gp_inputs.InputDim(nq, nu), nq));
    } catch (const learning::DataError& e) {
      throw InputError(FLAGS_gp, 0, "--gp", e.what());
    }
  }
  // One observer per log (the calibration log's is a separate instance); *corr gets the
  // GP correction of a learned observer (for its variance).
  auto make_observer = [&](std::shared_ptr<GpCorrection>* corr) {
    std::unique_ptr<DisturbanceObserver> o;
    if (!FLAGS_gains.empty()) {
      o = MakeScheduleObserver(model, ReadGainsFile(FLAGS_gains), options);
      if (gp) {  // the tuned schedule with the learned correction of eq. (14)
        *corr = std::make_shared<GpCorrection>(gp, nq, nu, gp_inputs);
        o->SetModelCorrection(*corr);
      }
    } else if (FLAGS_observer == "learned") {
      *corr = std::make_shared<GpCorrection>(gp, nq, nu, gp_inputs);
      o = MakeLearnedConstantGainObserver(model, FLAGS_gamma0, *corr, options);
    } else if (FLAGS_observer == "constant") {
      o = MakeConstantGainObserver(model, FLAGS_gamma0, options);
    } else {
      o = MakeVariableGainObserver(model, vparams, options);
    }
    return o;
  };
  std::shared_ptr<GpCorrection> gp_corr;
  std::unique_ptr<DisturbanceObserver> obs = make_observer(&gp_corr);

  // The covariance model: calibrated on the contact-free log, or read.
  TauCovarianceModel cov_model;
  nlohmann::json cal_json;
  if (!FLAGS_calibration_log.empty()) {
    const LogData cal = ReadLog(FLAGS_calibration_log, model);
    std::shared_ptr<GpCorrection> cal_corr;
    auto cal_obs = make_observer(&cal_corr);
    const EstimateLog cal_est = RunObserver(cal_obs.get(), cal.t, cal.q, cal.u);
    if (cal_est.rejected > 0) {
      LOG(WARNING) << FLAGS_calibration_log << ": " << cal_est.rejected
                   << " samples rejected by the observer (estimate held)";
    }
    Eigen::MatrixXd gp_var(cal.t.size(), cal_corr ? nq : 0);
    if (cal_corr) {
      Eigen::VectorXd mean, var;
      for (Eigen::Index k = 0; k < cal.t.size(); ++k) {
        cal_corr->CalcWithVariance(cal.q.row(k).transpose(), cal.u.row(k).transpose(), &mean, &var);
        gp_var.row(k) = var.transpose();
      }
    }
    // The noise term is gamma W / 2 at the calibration run's mean gain.
    const double gamma_cal = cal_est.gamma.mean();
    CovarianceCalibration c;
    try {
      c = CalibrateTauCovariance(cal.t, cal.u, cal_est.tau_hat, gp_var, gamma_cal, cal_options);
    } catch (const InputError& e) {
      throw InputError(FLAGS_calibration_log, 0, "--calibration_log", e.what());
    }
    cov_model = c.model;
    if (std::string e; !cov_model.IsValid(&e)) {
      throw InputError(FLAGS_calibration_log, 0, "--calibration_log",
                       "the calibrated covariance is unusable (" + e +
                           "): is the log noise-free or too short?");
    }
    cal_json = {{"log", FLAGS_calibration_log},
                {"samples", c.samples},
                {"hold_windows", c.windows},
                {"window_time_s", c.window_time},
                {"trace_noise_N2", c.noise_cov.trace()},
                {"trace_mean_gp_N2", c.mean_gp_cov.trace()},
                {"trace_model_error_N2", cov_model.model_error.trace()},
                {"trace_second_moment_N2", c.second_moment.trace()},
                {"clipped_trace_N2", c.clipped_trace}};
    WriteFileAtomic((out / "covariance.json").string(), CovarianceJson(cov_model).dump(2) + "\n");
  } else if (!FLAGS_covariance.empty()) {
    cov_model = ReadCovarianceFile(FLAGS_covariance, nq);
  }
  std::unique_ptr<TauCovariancePredictor> predictor;
  std::unique_ptr<ContactDetector> detector;
  if (detect) {
    predictor = std::make_unique<TauCovariancePredictor>(cov_model, gp_corr);
    detector = std::make_unique<ContactDetector>(nq, det_options);
  }

  CartesianForceMapper mapper(model, map_options);
  const int nseg = model.num_segments();
  const int f_blocks = point.given ? 1 : nseg;
  // Columns: t, tau_hat (nq), per block f_hat (3) + residual + rank, qhat (nq), gamma,
  // correction, status; with detection tau_hat_var (nq), per block f_cov (6), statistic,
  // above_on, in_contact.
  std::vector<std::string> cols = {"t"};
  for (int a = 0; a < nq; ++a) cols.push_back("tau_hat" + std::to_string(a));
  const int f_col = static_cast<int>(cols.size()) + 1;  // 1-based for gnuplot
  auto block_prefix = [&](int b) {
    return point.given ? std::string() : "tip" + std::to_string(b + 1) + "_";
  };
  for (int b = 0; b < f_blocks; ++b) {
    const std::string pre = block_prefix(b);
    for (int c = 0; c < 3; ++c) cols.push_back(pre + "f_hat" + std::to_string(c));
    cols.push_back(pre + "f_residual");
    cols.push_back(pre + "f_rank");
  }
  for (int a = 0; a < nq; ++a) cols.push_back("qhat" + std::to_string(a));
  cols.push_back("gamma");
  cols.push_back("correction");
  cols.push_back("status");
  if (detect) {
    for (int a = 0; a < nq; ++a) cols.push_back("tau_hat_var" + std::to_string(a));
    for (int b = 0; b < f_blocks; ++b) {
      for (const char* e : {"xx", "xy", "xz", "yy", "yz", "zz"}) {
        cols.push_back(block_prefix(b) + "f_cov_" + e);
      }
    }
    cols.push_back("statistic");
    cols.push_back("above_on");
    cols.push_back("in_contact");
  }
  Eigen::MatrixXd table_out(rows, static_cast<int>(cols.size()));

  Eigen::VectorXd qk(nq), uk(nu);
  std::vector<CartesianForce> tips;
  int64_t rejected = 0, above_on = 0;
  Eigen::MatrixXd tau_hat(rows, nq), cov(nq, nq);
  for (int k = 0; k < rows; ++k) {
    qk = q.row(k).transpose();
    uk = u.row(k).transpose();
    const UpdateStatus st = (k == 0 || !obs->is_reset()) ? obs->Reset(t[k], qk, uk)
                                                         : obs->Update(t[k], qk, uk);
    if (st != UpdateStatus::kOk) {
      ++rejected;
      LOG(WARNING) << FLAGS_log << ":" << table.lines[k] << ": sample rejected ("
                   << UpdateStatusName(st) << "); the estimate is held";
    }
    const Estimate& e = obs->estimate();
    tau_hat.row(k) = e.tau_hat.transpose();
    int c = 0;
    table_out(k, c++) = t[k];
    for (int a = 0; a < nq; ++a) table_out(k, c++) = e.tau_hat[a];
    if (point.given) {
      tips.resize(1);
      tips[0] = mapper.Map(qk, e.tau_hat, point.segment, point.s);
    } else {
      mapper.MapTips(qk, e.tau_hat, &tips);
    }
    for (const CartesianForce& f : tips) {
      for (int i = 0; i < 3; ++i) table_out(k, c++) = f.force[i];
      table_out(k, c++) = f.residual_norm;
      table_out(k, c++) = f.rank;
    }
    for (int a = 0; a < nq; ++a) table_out(k, c++) = e.qhat[a];
    table_out(k, c++) = e.gamma;
    table_out(k, c++) = e.correction;
    table_out(k, c++) = static_cast<int>(st);
    if (detect) {
      predictor->Calc(qk, uk, e.gamma, &cov);
      for (int a = 0; a < nq; ++a) table_out(k, c++) = cov(a, a);
      for (int b = 0; b < f_blocks; ++b) {
        const Eigen::Matrix3d cf = CalcForceCovariance(
            &mapper, qk, point.given ? point.segment : b, point.given ? point.s : 1.0, cov);
        for (const auto& [i, j] : {std::pair{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}) {
          table_out(k, c++) = cf(i, j);
        }
      }
      const DetectorSample ds = detector->Update(t[k], qk, e.tau_hat, cov, e.gamma);
      above_on += ds.above_on;
      table_out(k, c++) = ds.statistic;
      table_out(k, c++) = ds.above_on;
      table_out(k, c++) = ds.in_contact;
    }
    if (rows > FLAGS_progress_rows && FLAGS_progress_rows > 0 && (k + 1) % FLAGS_progress_rows == 0) {
      std::cerr << "softdob_estimate: " << k + 1 << " / " << rows << " rows\n";
    }
  }
  WriteCsv((out / "estimate.csv").string(), cols, table_out);

  // Events and their localisation.
  std::vector<ContactEvent> events;
  nlohmann::json events_json = nlohmann::json::array();
  if (detect) {
    detector->Finish();
    events = detector->events();
    ContactLocaliser localiser(model);
    std::vector<std::string> ecols = {"event", "t_start", "t_detect", "t_end", "t_peak",
                                      "peak_statistic", "peak_tau_norm", "max_tau_norm"};
    if (FLAGS_localise) {
      for (const char* c : {"segment", "s", "p0", "p1", "p2", "f0", "f1", "f2", "f_norm",
                            "chi2", "residual", "ambiguous", "runner_up_segment",
                            "runner_up_s", "runner_up_chi2"}) {
        ecols.push_back(c);
      }
    }
    Eigen::MatrixXd etab(events.size(), ecols.size());
    for (size_t i = 0; i < events.size(); ++i) {
      const ContactEvent& ev = events[i];
      int c = 0;
      for (double v : {double(i + 1), ev.t_start, ev.t_detect, ev.t_end, ev.t_peak,
                       ev.peak_statistic, ev.peak_tau_norm, ev.max_tau_norm}) {
        etab(i, c++) = v;
      }
      nlohmann::json ej = {{"t_start_s", ev.t_start},       {"t_detect_s", ev.t_detect},
                           {"t_end_s", ev.t_end},           {"t_peak_s", ev.t_peak},
                           {"peak_statistic", ev.peak_statistic},
                           {"peak_tau_norm_N", ev.peak_tau_norm}};
      if (FLAGS_localise) {
        // The contact's own part of tau_hat at the peak (the baseline before the event,
        // decayed by the observer's exp(-int gamma)), with the detector's covariance.
        // Its covariance: the posture's bias cancels in the difference from the baseline,
        // the noise at the two samples stays, (1 + decay^2) gamma W / 2.
        const double d = ev.decay_to_peak;
        const Eigen::MatrixXd cov_c = (1.0 + d * d) * 0.5 * cov_model.gamma * cov_model.noise_intensity;
        const Localisation L = localiser.Localise(ev.peak_q, ev.ContactTau(), cov_c);
        const ContactCandidate& b = L.best;
        for (double v : {double(b.segment + 1), b.s, b.point.x(), b.point.y(), b.point.z(),
                         b.force.x(), b.force.y(), b.force.z(), b.force.norm(), b.chi2,
                         b.residual_norm, double(L.ambiguous), double(L.runner_up.segment + 1),
                         L.runner_up.s, L.runner_up.chi2}) {
          etab(i, c++) = v;
        }
        ej["segment"] = b.segment + 1;
        ej["s"] = b.s;
        ej["point_m"] = ToVector(b.point);
        ej["force_N"] = ToVector(b.force);
        ej["chi2"] = b.chi2;
        ej["residual_N"] = b.residual_norm;
        ej["ambiguous"] = L.ambiguous;
      }
      events_json.push_back(ej);
    }
    WriteCsv((out / "events.csv").string(), ecols, etab);
  }

  nlohmann::json j;
  j["model"] = FLAGS_model;
  j["log"] = FLAGS_log;
  j["observer"] = FLAGS_gains.empty() ? FLAGS_observer : "gains";
  if (!FLAGS_gains.empty()) j["gains_file"] = FLAGS_gains;
  j["observer_description"] = obs->gain()->Describe();
  j["gamma0_per_s"] = FLAGS_gamma0;
  if (!FLAGS_gp.empty()) {
    j["gp"] = FLAGS_gp;
    j["gp_input"] = FLAGS_gp_input;
  }
  if (FLAGS_observer == "variable" && FLAGS_gains.empty()) {
    j["pole_per_s"] = FLAGS_p;
    j["weight_s2_per_m"] = FLAGS_weight;
  }
  j["hold"] = FLAGS_hold;
  j["rows"] = rows;
  j["rejected_samples"] = rejected;
  j["gain_fallback_steps"] = obs->fallback_steps();
  j["t_final_s"] = t[rows - 1];
  j["tau_hat_final_N"] = ToVector(tau_hat.row(rows - 1).transpose());
  if (point.given) {
    j["point"] = {{"segment", point.segment + 1}, {"s", point.s}};
    j["f_hat_final_N"] = ToVector(tips[0].force);
    j["f_residual_final_N"] = tips[0].residual_norm;
    j["f_rank_final"] = tips[0].rank;
  }
  if (detect) {
    j["detection"] = {{"covariance", CovarianceJson(cov_model)},
                      {"covariance_file", FLAGS_covariance},
                      {"false_alarm_rate", det_options.false_alarm_rate},
                      {"false_alarm_rate_definition",
                       "per-sample probability that a contact-free sample exceeds the ON "
                       "threshold (not the rate of declared events)"},
                      {"on_threshold", detector->on_threshold()},
                      {"off_threshold", detector->off_threshold()},
                      {"min_duration_s", det_options.min_duration},
                      {"min_off_duration_s", det_options.min_off_duration},
                      {"fraction_above_on", rows ? double(above_on) / rows : 0.0},
                      {"events", events_json}};
    if (!cal_json.is_null()) j["detection"]["calibration"] = cal_json;
  }
  j["has_ground_truth"] = truth;
  if (truth) {
    const Eigen::MatrixXd tau_ext = table.Columns("tau_ext");
    const EstimateErrors e = CalcEstimateErrors(t, tau_hat, tau_ext);
    j["contact_time_s"] = e.has_contact ? nlohmann::json(e.contact_time) : nlohmann::json();
    j["steady_state_error_N"] = e.steady_state_error;
    j["steady_state_error_relative"] = e.steady_state_error_relative;
    j["peak_error_before_contact_N"] = e.peak_error_before_contact;
    j["rmse_N"] = e.rmse;
    j["rmse_per_component_N"] = ToVector(e.rmse_per_component);
    if (point.given && f_truth) {
      const Eigen::Vector3d f_ext = table.Columns("f_ext").row(rows - 1).transpose();
      j["f_error_final_N"] = (tips[0].force - f_ext).norm();
    }
  }
  j["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");

  bool plotted = false;
  if (FLAGS_plots && GnuplotAvailable()) {
    const int f_truth_col = 2 + nq + nu + (truth ? nq : 0);
    const std::string abs_log = std::filesystem::absolute(FLAGS_log).string();
    plotted = RunGnuplot((out / "estimate.png").string(),
                         PlotScript(out, abs_log, nq, nu, truth, point.given, f_truth, f_col,
                                    f_truth_col, events));
  }
  std::cout << "softdob_estimate: " << rows << " rows, " << rejected << " rejected; wrote "
            << (out / "estimate.csv").string() << ", summary.json"
            << (detect ? ", events.csv (" + std::to_string(events.size()) + " events)" : "")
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
