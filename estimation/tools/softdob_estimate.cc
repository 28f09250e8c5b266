// softdob_estimate: the online estimator (estimation/estimator.h) over a logged run: a
// disturbance observer (paper eq. 11, 12, 14 or a tuned schedule of eq. 3), the Cartesian
// force at body points and, with --calibration_log or --covariance, the covariance of the
// estimate, contact detection and localisation.
//
//   softdob_estimate --model=data/models/paper_simulation.yaml --log=out/sim1/log.csv
//       --observer=variable --out=out/est1 [--point=2:0.5] [--calibration_log=FREE.csv]
//
// Writes OUT/estimate.csv, OUT/summary.json, OUT/events.csv (with detection),
// OUT/posterior.csv and OUT/localisation_history.csv (with localisation, docs/contact.md),
// OUT/localised_force.csv (the force at each event's localised point), OUT/contacts.csv
// (with true contacts: the per-contact table of evaluation.h), OUT/covariance.json (with
// --calibration_log) and, with gnuplot, OUT/estimate.png and OUT/events.png
// (internal/estimate_plots.h). Exit 0 on success, 2 on bad input (message on stderr).

#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "estimation/estimator.h"
#include "estimation/estimator_io.h"
#include "estimation/estimator_settings.h"
#include "estimation/evaluation.h"
#include "estimation/gains_io.h"
#include "estimation/input_scales.h"
#include "estimation/sensitivity.h"
#include "estimation/internal/estimate_html.h"
#include "estimation/internal/estimate_plots.h"
#include "estimation/internal/estimate_report.h"
#include "learning/errors.h"
#include "learning/gp_io.h"
#include "problems/errors.h"
#include "problems/internal/gnuplot.h"
#include "problems/internal/tool_main.h"
#include "problems/model_io.h"
#include "problems/csv_table.h"
#include "problems/motion_log.h"

// softdob_estimate's defaults are EstimatorSettings' (estimator_settings.h), which the Python
// module shares.
static const softdob::EstimatorSettings kDefaults;

DEFINE_string(model, "", "Model file (YAML, SI units; see problems/model_io.h). Required.");
DEFINE_string(log, "",
              "Log CSV with columns t [s], q0.. [m] (nq of the model), u0.. (nu of the model: "
              "N m for paired torques, Pa for chambers); optional ground truth tau_ext0.. [N], "
              "f_ext0..2 [N], p_ext0..2 [m] (softdob_simulate's log.csv). t strictly "
              "increasing; any sample interval. Required.");
DEFINE_string(observer, kDefaults.observer.c_str(),
              "constant: eq. (11), gamma = gamma0; variable: eq. (12), third-order filter of q "
              "with pole p and gamma = gamma0 / (2 (1 + ||weight * eta3||^2)); learned: eq. (14) "
              "(sign corrected, tau_hat = gamma0 D (q - qhat)) with Psi_hat from --gp, "
              "constant gain gamma0 (the paper's arm: 0.5); momentum: the full-dynamics "
              "generalised-momentum observer on model (1) (needs the segment masses; qd from a "
              "filtered derivative of q, --velocity_bandwidth), gain gamma0, + Psi_hat with --gp. "
              "Use momentum when softdob_identify warns that inertia matters.");
DEFINE_string(gp, kDefaults.gp.c_str(),
              "GP model file of Psi_hat (softdob_learn_psi's gp.yaml), with --observer=learned or "
              "--gains.");
DEFINE_string(gp_input, kDefaults.gp_input.c_str(),
              "--observer=learned: GP input, q, qu ([q; gp_u_scale u]) or u (gp_u_scale u). Default: "
              "the one gp.yaml records (a different one given here is refused).");
DEFINE_double(gp_u_scale, kDefaults.gp_u_scale,
              "Scale of u in the GP input (qu, u) [1 / unit of u], >= 0. 0 (default): the one "
              "gp.yaml records (softdob_learn_psi's, by default 1 / the range of u in its "
              "training log; a different one given here is refused); for a gp.yaml without a "
              "record (before issue 19) 1e-5, the scale those files were trained with.");
DEFINE_bool(gp_gate, kDefaults.gp_gate,
            "Apply Psi_hat in proportion to the GP's certainty 1 - var / sigma_f^2 (learned_observer.h): "
            "the nominal observer far from the training data. false: the paper's Psi_hat = GP mean.");
DEFINE_double(gp_gate_lower, kDefaults.gp_gate_lower, "Certainty at or below which Psi_hat = 0 (--gp_gate).");
DEFINE_double(gp_gate_upper, kDefaults.gp_gate_upper, "Certainty at or above which Psi_hat = the GP mean (--gp_gate).");
DEFINE_string(gains, kDefaults.gains.c_str(),
              "Gains file (YAML, estimation/gains_io.h; softdob_tune writes it): the gain-schedule "
              "observer of eq. (3) with those gains. Overrides --observer, --gamma0, --p, --weight; "
              "with --gp the learned correction Psi_hat of eq. (14) is added to it.");
DEFINE_double(max_gap, kDefaults.max_gap,
              "Largest accepted interval between log samples [s] (a longer hole, e.g. dropped "
              "motion-capture frames, is an error naming the line); 0: no limit. The observer "
              "itself is exact for any interval.");
DEFINE_double(gamma0, kDefaults.gamma0, "gamma0 [1/s], > 0 (paper: 10).");
DEFINE_double(p, kDefaults.p, "Pole p of the eq. (12) filter [1/s], > 0 (paper: 10).");
DEFINE_double(weight, kDefaults.weight, "Desensitisation weight w of eq. (12) [s^2/m], >= 0 (paper: 10).");
DEFINE_double(velocity_bandwidth, kDefaults.velocity_bandwidth,
              "--observer=momentum: bandwidth w [rad/s] of the filtered derivative "
              "s w^2 / (s^2 + 2 zeta w s + w^2) that gives qd from q (delay 2 zeta / w; keep w well "
              "below the Nyquist rate pi / dt).");
DEFINE_double(velocity_zeta, kDefaults.velocity_zeta, "--observer=momentum: damping ratio zeta of that filter.");
DEFINE_string(hold, kDefaults.hold.c_str(),
              "Inputs between samples: foh (linear, default) or zoh (held at the new sample).");
DEFINE_string(point, kDefaults.point.c_str(),
              "Body point SEG:S for the Cartesian map f = pinv(Jc^T) tau_hat: segment SEG in "
              "1..n (base to tip), fraction S in [0, 1] along it. Repeatable (--point=1:1 "
              "--point=2:0.5) or a comma list (--point=1:1,2:0.5); all (or none given): each "
              "segment tip. estimate.csv's force columns: f_hat0..2, f_residual, f_rank, f_cov_* "
              "for one point; prefixed point1_, point2_, .. for several (the order given); "
              "tip1_, tip2_, .. for the tips. summary.json's points lists them.");
DEFINE_string(pinv, kDefaults.pinv.c_str(), "Pseudo-inverse of Jc^T: truncated or damped.");
DEFINE_double(pinv_tol, kDefaults.pinv_tol, "truncated: relative singular-value cut-off, in (0, 1).");
DEFINE_double(pinv_damping, kDefaults.pinv_damping, "damped: lambda (dimensionless, like Jc [m/m]), >= 0.");
DEFINE_string(calibration_log, "",
              "Contact-free log (same columns as --log) for the covariance of tau_hat: run "
              "through the same observer, it gives Theorem 3's noise term gamma W / 2 [N^2], "
              "the GP's variance (learned observer) and the model-error term [N^2]; written to "
              "OUT/covariance.json. Enables detection, covariance columns and events.csv.");
DEFINE_string(covariance, "",
              "Covariance model (JSON, OUT/covariance.json of an earlier run: gamma [1/s], "
              "noise_intensity W [N^2 s], model_error [N^2], use_gp_variance, gp_variance_scale in [0, 1]). Alternative to "
              "--calibration_log.");
DEFINE_string(detector, kDefaults.detector.c_str(),
              "Contact detection: change (a sequential change test on the load against its pre-contact "
              "baseline, a false-event rate per minute; change_test.h, docs/detection.md) or threshold "
              "(the per-sample chi-square test with hysteresis; contact_detector.h).");
DEFINE_double(false_event_rate, kDefaults.false_event_rate,
              "Change detector: false contact events per minute of contact-free motion you accept (> 0); "
              "the onset threshold is calibrated for it on --calibration_log (covariance.json keeps the "
              "counts, so a later --covariance run may set another rate).");
DEFINE_double(change_threshold, kDefaults.change_threshold,
              "Change detector: the onset threshold on the GLR statistic itself (> 0; 0: from "
              "--false_event_rate and the calibration). For experts.");
DEFINE_double(release_threshold, kDefaults.release_threshold,
              "Change detector: the release CUSUM's threshold (log-likelihood ratio, > 0): larger ends "
              "events later and splits fewer held contacts.");
DEFINE_bool(sensitivity, false,
            "Change detector: write OUT/sensitivity.csv (and sensitivity.png): the smallest force normal to "
            "the backbone at each body point the test detects with --sensitivity_probability within "
            "--sensitivity_within s at rest, best and worst direction [N], along the log "
            "(docs/detection.md).");
DEFINE_double(sensitivity_interval, 1.0, "The sensitivity map's period along the log [s], > 0.");
DEFINE_double(sensitivity_within, 0.8, "The sensitivity map's detection time [s], >= 0.2 (the shortest window).");
DEFINE_double(sensitivity_probability, 0.95, "The sensitivity map's detection probability, in (0, 1).");
DEFINE_int32(sensitivity_cells, 20, "The sensitivity map's points per segment, >= 1.");
DEFINE_double(false_alarm_rate, kDefaults.false_alarm_rate,
              "Detector: per-sample probability (in (0, 0.5), dimensionless) that a "
              "contact-free sample exceeds the ON threshold chi2_{1-rate}(nq). NOT the rate "
              "of declared events (the estimate is time-correlated; see contact_detector.h).");
DEFINE_double(release_rate, kDefaults.release_rate,
              "Detector hysteresis: OFF threshold chi2_{1-release_rate}(nq), release_rate in "
              "[false_alarm_rate, 1) (dimensionless; 0.5: the median).");
DEFINE_double(min_duration, kDefaults.min_duration, "Detector: seconds above OFF before a contact is declared [s], >= 0.");
DEFINE_double(min_off_duration, kDefaults.min_off_duration, "Detector: seconds below OFF before a contact ends [s], >= 0.");
DEFINE_double(calibration_settle, kDefaults.calibration_settle,
              "Covariance calibration: seconds skipped at the start of the calibration log and "
              "after each change of u before a hold window [s]; <= 0: 5 / gamma.");
DEFINE_bool(calibration_motion, kDefaults.calibration_motion,
            "Covariance calibration: fit the motion term (the covariance grows with the filtered "
            "speed and acceleration of q; estimate_covariance.h). The calibration log must then "
            "hold contact-free steps and ramps (>= 20 / gamma0 s of motion) besides its holds; "
            "false: holds only, a covariance that holds at rest.");
DEFINE_double(calibration_u_tolerance, kDefaults.calibration_u_tolerance,
              "Covariance calibration: largest change of u within a hold, in u's unit (N m for "
              "torques, Pa for pressures), >= 0. 0 (default): from the calibration log, 1e-3 of "
              "the largest range of a u coordinate (or 8 sd of u's sample noise when larger); "
              "summary.json's calibration.u_tolerance says what was used.");
DEFINE_double(calibration_min_window, kDefaults.calibration_min_window,
              "Covariance calibration: shortest hold window [s] of the noise term (after "
              "--calibration_settle); <= 0: 4 / gamma. A hold counts when it lasts the settle "
              "time plus this: at gamma0 = 0.5, 10 + 8 = 18 s; a warning says when holds fall "
              "short.");
DEFINE_bool(localise, kDefaults.localise,
            "With detection: localise each event: its settled contact load against the "
            "pre-contact baseline (contact_load.h), then the posterior over the body point and "
            "the force there, a credible set and an ambiguity flag (contact_inference.h); "
            "provisional at detection, refined while the event lasts, final at its end.");
DEFINE_string(localise_covariance, kDefaults.localise_covariance.c_str(),
              "With detection: the covariance of an event's contact load the inference starts "
              "from (estimator.h, LocalisationCovariance), before --localise_model_error: noise "
              "(default): the plateau's and the baseline's noise; model_error: plus twice the "
              "model-error term; predicted: plus the non-noise part of the detector's covariance "
              "at the event's peak.");
DEFINE_bool(localise_with_model_error, kDefaults.localise_with_model_error,
            "Same as --localise_covariance=model_error (kept for old scripts).");
DEFINE_double(localise_ambiguity_chi2, kDefaults.localise_ambiguity_chi2,
              "events.csv's runner_up and ambiguous_predicted: a point more than "
              "--localise_min_separation away within this chi2 of the best (>= 0).");
DEFINE_double(localise_min_separation, kDefaults.localise_min_separation,
              "Distance along the body [segment lengths] for the runner-up (>= 0).");
DEFINE_int32(localise_cells, kDefaults.localise_cells,
             "Contact inference: grid cells per segment (4..10000); the best cell is refined.");
DEFINE_double(localise_level, kDefaults.localise_level,
              "Contact inference: level of the credible set of body points, in (0, 1).");
DEFINE_double(localise_friction, kDefaults.localise_friction,
              "Contact inference: the force is normal to the backbone with a Gaussian prior on "
              "its tangential part of standard deviation this x the normal force (a friction "
              "coefficient, >= 0; 0: normal only).");
DEFINE_bool(localise_free_force, kDefaults.localise_free_force,
            "Contact inference: a free 3-D force instead (the tangential part is poorly observed).");
DEFINE_double(localise_model_error, kDefaults.localise_model_error,
              "Contact inference: relative model error kappa (>= 0): the likelihood's covariance "
              "is inflated by 1 + kappa^2 d2 / nq, d2 the load's squared Mahalanobis norm. "
              "Calibrate it on pushes at known points: a run with --contacts writes summary.json's "
              "contact_calibration.kappa.");
DEFINE_double(localise_max_width, kDefaults.localise_max_width,
              "Contact inference: a credible set wider than this [segment lengths] is flagged "
              "ambiguous (> 0).");
DEFINE_double(localise_max_force_spread, kDefaults.localise_max_force_spread,
              "Contact inference: flagged ambiguous when the largest force over the credible set "
              "exceeds the smallest by more than this factor (>= 1).");
DEFINE_double(localise_settle_fraction, kDefaults.localise_settle_fraction,
              "Contact load: the plateau averaged starts this fraction into the event, in [0, 0.9).");
DEFINE_double(localise_refine_interval, kDefaults.localise_refine_interval,
              "Contact load: an open event's localisation is refined every this many seconds (> 0).");
DEFINE_string(contacts, "",
              "True contacts (contacts.csv of the twins: contact, kind, t_on, t_off [s], segment, "
              "s, f0..2 [N]) to score the events against (evaluation.h, the protocol of "
              "softdob_reproduce). Default: NAME_contacts.csv next to a log NAME_log.csv "
              "(softdob_mujoco_twin's) if there is one, else the log's own truth when it has "
              "f_ext0..2 and p_ext0..2 (softdob_twin, softdob_simulate: runs of ||f_ext|| > "
              "0.01 N, the body point nearest p_ext at q_clean; ContactsFromTruth); log: that "
              "always; none: do not score. Writes OUT/contacts.csv and summary.json's contacts "
              "block; needs detection.");
DEFINE_double(onset_tolerance, 0.2,
              "--contacts: an event starting up to this long [s] before a contact's onset "
              "still belongs to it (the protocol's tolerance), >= 0.");
DEFINE_double(min_true_force, 0.05,
              "--contacts: true force [N] at an event's peak below which no force ratio or "
              "direction is scored, >= 0.");
DEFINE_string(out, "", "Output folder (created; must be writable). Required.");
DEFINE_bool(plots, true, "Write PNG plots when gnuplot is installed.");
DEFINE_bool(report, true,
            "Write OUT/report.html: the plots, events, contacts, summary and flags on one page "
            "that opens from the folder (no network, no script library).");
DEFINE_int32(progress_rows, 20000,
             "Print a progress line every this many rows on stderr (logs longer than it).");

namespace softdob {
namespace {

// The estimator's settings (estimator_settings.h) from the flags of the same names.
EstimatorSettings SettingsFromFlags() {
  EstimatorSettings s;
  s.observer = FLAGS_observer;
  s.gp = FLAGS_gp;
  s.gp_input = FLAGS_gp_input;
  s.gp_u_scale = FLAGS_gp_u_scale;
  s.gp_gate = FLAGS_gp_gate;
  s.gp_gate_lower = FLAGS_gp_gate_lower;
  s.gp_gate_upper = FLAGS_gp_gate_upper;
  s.gains = FLAGS_gains;
  s.gamma0 = FLAGS_gamma0;
  s.p = FLAGS_p;
  s.weight = FLAGS_weight;
  s.velocity_bandwidth = FLAGS_velocity_bandwidth;
  s.velocity_zeta = FLAGS_velocity_zeta;
  s.hold = FLAGS_hold;
  s.max_gap = FLAGS_max_gap;
  s.point = FLAGS_point;
  s.pinv = FLAGS_pinv;
  s.pinv_tol = FLAGS_pinv_tol;
  s.pinv_damping = FLAGS_pinv_damping;
  s.detector = FLAGS_detector;
  s.false_event_rate = FLAGS_false_event_rate;
  s.change_threshold = FLAGS_change_threshold;
  s.release_threshold = FLAGS_release_threshold;
  s.false_alarm_rate = FLAGS_false_alarm_rate;
  s.release_rate = FLAGS_release_rate;
  s.min_duration = FLAGS_min_duration;
  s.min_off_duration = FLAGS_min_off_duration;
  s.calibration_settle = FLAGS_calibration_settle;
  s.calibration_motion = FLAGS_calibration_motion;
  s.calibration_u_tolerance = FLAGS_calibration_u_tolerance;
  s.calibration_min_window = FLAGS_calibration_min_window;
  s.localise = FLAGS_localise;
  s.localise_covariance = FLAGS_localise_covariance;
  s.localise_with_model_error = FLAGS_localise_with_model_error;
  s.localise_ambiguity_chi2 = FLAGS_localise_ambiguity_chi2;
  s.localise_min_separation = FLAGS_localise_min_separation;
  s.localise_cells = FLAGS_localise_cells;
  s.localise_level = FLAGS_localise_level;
  s.localise_friction = FLAGS_localise_friction;
  s.localise_free_force = FLAGS_localise_free_force;
  s.localise_model_error = FLAGS_localise_model_error;
  s.localise_max_width = FLAGS_localise_max_width;
  s.localise_max_force_spread = FLAGS_localise_max_force_spread;
  s.localise_settle_fraction = FLAGS_localise_settle_fraction;
  s.localise_refine_interval = FLAGS_localise_refine_interval;
  for (const char* name : {"gp_input", "localise_covariance"}) {
    if (!gflags::GetCommandLineFlagInfoOrDie(name).is_default) s.given.insert(name);
  }
  return s;
}

// --calibration_log: calibrates the covariance on it through the same observer and writes
// covariance.json; --covariance: reads it. Returns summary.json's calibration block.
nlohmann::json SetCovariance(const Model& model, const EstimatorSettings& s,
                             const std::filesystem::path& out, EstimatorOptions* o) {
  if (!FLAGS_covariance.empty()) o->covariance = ReadCovarianceFile(FLAGS_covariance, model.nq());
  if (FLAGS_calibration_log.empty()) return nullptr;
  std::vector<std::string> warnings;
  const CovarianceCalibration c =
      CalibrateCovarianceFromLog(model, *o, ReadEstimatorLog(FLAGS_calibration_log, model, s), s, &warnings);
  for (const std::string& w : warnings) LOG(WARNING) << w;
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

// summary.json's contact_calibration: the relative model error kappa of the contact
// inference (CalibrateContactModelError) from the detected, localised contacts at their TRUE
// points: what --localise_model_error takes for other runs of the arm (never for this one).
nlohmann::json CalibrateOnContacts(const Estimator& est, const std::vector<TrueContact>& contacts,
                                   const Evaluation& e) {
  std::vector<KnownContact> known;
  for (size_t c = 0; c < contacts.size(); ++c) {
    const EventMatch& m = e.matches[c];
    if (m.status != MatchStatus::kDetected || !est.events()[m.event].localised) continue;
    const LocalisedEvent& le = est.events()[m.event];
    known.push_back({le.load.q, le.load.tau, le.contact_cov, contacts[c].segment - 1, contacts[c].s});
  }
  const ContactModelErrorCalibration k = CalibrateContactModelError(est.model(), known, est.options().inference);
  return {{"contacts", k.contacts}, {"dof", k.dof}, {"mean_chi2", k.mean_chi2},
          {"kappa", k.kappa}, {"mean_inflated_chi2", k.mean_inflated}};
}

// --contacts: the file given, or NAME_contacts.csv next to a log NAME_log.csv; "" none
// (then, by default, the log's truth).
std::string ContactsFile() {
  if (FLAGS_contacts == "none" || FLAGS_contacts == "log") return "";
  if (!FLAGS_contacts.empty()) return FLAGS_contacts;
  const std::string suffix = "_log.csv";
  const std::string& log = FLAGS_log;
  if (log.size() <= suffix.size() || log.compare(log.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return "";
  }
  const std::string guess = log.substr(0, log.size() - suffix.size()) + "_contacts.csv";
  return std::filesystem::exists(guess) ? guess : "";
}

// Scores the events against the true contacts (the protocol's matching, evaluation.h) and
// writes OUT/contacts.csv; returns summary.json's contacts block (null without contacts).
nlohmann::json ScoreContacts(const Estimator& est, const MotionLog& log,
                             const std::filesystem::path& out, std::vector<TrueContact>* list) {
  std::string file = ContactsFile();
  const bool from_log = file.empty() && FLAGS_contacts != "none" && log.HasColumns("f_ext", 3) &&
                        log.HasColumns("p_ext", 3);
  if (FLAGS_contacts == "log" && !from_log) {
    throw InputError(FLAGS_log, 0, "--contacts=log", "the log has no f_ext0..2 and p_ext0..2");
  }
  if (from_log) file = FLAGS_log + " (f_ext, p_ext)";
  if (file.empty()) return nullptr;
  if (!est.detector()) {
    if (FLAGS_contacts.empty()) {  // found by default: say so, and go on without scoring
      LOG(INFO) << file << ": not scored (scoring contacts needs detection: --calibration_log or --covariance)";
      return nullptr;
    }
    throw InputError("", 0, "--contacts", "scoring contacts needs detection (--calibration_log or --covariance)");
  }
  EvaluationOptions eo;
  eo.onset_tolerance = FLAGS_onset_tolerance;
  eo.min_true_force = FLAGS_min_true_force;
  if (std::string e; !eo.IsValid(&e)) throw InputError("", 0, "--onset_tolerance/--min_true_force", e);
  const Eigen::MatrixXd& q_truth =
      log.HasColumns("q_clean", est.model().nq()) ? log.table.Columns("q_clean") : log.q;
  const std::vector<TrueContact> contacts =
      from_log ? ContactsFromTruth(est.model(), log.t, q_truth, log.table.Columns("f_ext"),
                                   log.table.Columns("p_ext"))
               : ReadContacts(file);
  *list = contacts;
  const std::vector<ScoredEvent> events = ScoredEventsOf(est.events(), est.options().localise);
  Eigen::MatrixXd f(0, 3);
  if (log.HasColumns("f_ext", 3)) f = log.table.Columns("f_ext");
  const Eigen::VectorXd t = f.rows() > 0 ? log.t : Eigen::VectorXd();
  const Evaluation e = EvaluateEvents(contacts, events, t, f, eo);
  WriteCsv((out / "contacts.csv").string(), ContactScoreColumns(), ContactScoreTable(contacts, events, e));
  nlohmann::json j = ContactsJson(file, contacts, events, e, eo);
  if (est.options().localise) j["contact_calibration"] = CalibrateOnContacts(est, contacts, e);
  return j;
}

// OUT/posterior.csv and OUT/localisation_history.csv (estimator_io.h) when events were localised.
void WriteInference(const Estimator& est, const std::filesystem::path& out) {
  if (!est.detector() || !est.options().localise) return;
  WriteCsv((out / "posterior.csv").string(), PosteriorTableColumns(), PosteriorTable(est.events()));
  WriteCsv((out / "localisation_history.csv").string(), LocalisationHistoryColumns(),
           LocalisationHistoryTable(est.events()));
}

// OUT/sensitivity.csv and .png (sensitivity.h) with --sensitivity; returns the file names.
std::string WriteSensitivity(const Estimator& est, const MotionLog& log, const EstimateCsvLayout& layout,
                             const Eigen::MatrixXd& table, const std::filesystem::path& out) {
  if (!FLAGS_sensitivity) return "";
  if (FLAGS_sensitivity_cells < 1) throw InputError("", 0, "--sensitivity_cells", "must be >= 1");
  const auto& cols = layout.columns();
  const Eigen::Index g = std::find(cols.begin(), cols.end(), "gamma") - cols.begin();
  const Eigen::MatrixXd map = SensitivityTable(est, log.t, log.q, table.col(g), FLAGS_sensitivity_interval,
                                               FLAGS_sensitivity_within, FLAGS_sensitivity_probability,
                                               FLAGS_sensitivity_cells);
  WriteCsv((out / "sensitivity.csv").string(), SensitivityColumns(), map);
  if (FLAGS_plots && GnuplotAvailable() && map.rows() > 0) {
    RunGnuplot((out / "sensitivity.png").string(),
               SensitivityPlotScript(out, map(0, 0), map(map.rows() - 1, 0), FLAGS_sensitivity_within,
                                     FLAGS_sensitivity_probability,
                                     est.options().localise && !est.events().empty()));
  }
  return ", sensitivity.csv";
}

// OUT/localised_force.csv (estimate_plots.h) when an event was localised; its table.
Eigen::MatrixXd WriteLocalisedForce(const Estimator& est, const MotionLog& log,
                                    const Eigen::MatrixXd& tau_hat, const std::filesystem::path& out) {
  if (!est.detector() || !est.options().localise) return {};
  const Eigen::MatrixXd table = LocalisedForceTable(est.model(), est.options().map, log.t, log.q,
                                                    tau_hat, est.events());
  if (table.rows() > 0) WriteCsv((out / "localised_force.csv").string(), LocalisedForceColumns(), table);
  return table;
}

// OUT/estimate.png and (with events) OUT/events.png, when gnuplot is installed.
bool WritePlots(const Estimator& est, const MotionLog& log, const EstimateCsvLayout& layout,
                const Eigen::MatrixXd& table, const Eigen::MatrixXd& localised_force,
                const std::vector<TrueContact>& contacts, const std::filesystem::path& out) {
  if (!FLAGS_plots || !GnuplotAvailable()) return false;
  EstimatePlotInput in;
  in.out = out;
  in.log_path = std::filesystem::absolute(FLAGS_log).string();
  in.log = &log.table;
  in.estimate = &table;
  in.estimate_columns = &layout.columns();
  in.localised_force = &localised_force;
  in.events = &est.events();
  in.contacts = contacts;
  in.points = est.points();
  in.prefixes = layout.prefixes();
  in.nq = est.model().nq();
  if (est.detector()) {
    in.detection = true;
    in.on_threshold = est.detector()->on_threshold();
    in.off_threshold = est.detector()->off_threshold();
  }
  bool ok = RunGnuplot((out / "estimate.png").string(), EstimatePlotScript(in));
  if (!est.events().empty()) ok = RunGnuplot((out / "events.png").string(), EventsPlotScript(in)) && ok;
  return ok;
}

// OUT/report.html (estimate_html.h) from the files the run wrote; returns whether it did.
bool WriteReport(const nlohmann::json& summary, const std::filesystem::path& out) {
  if (!FLAGS_report) return false;
  ReportInput in;
  in.title = std::filesystem::path(FLAGS_log).filename().string();
  in.summary = summary;
  for (const auto& [file, table] : {std::pair{"events.csv", &in.events}, {"contacts.csv", &in.contacts}}) {
    if (!std::filesystem::exists(out / file)) continue;
    const CsvTable t = ReadCsv((out / file).string(), 0);
    *table = {t.columns, t.data};
  }
  for (const char* img : {"estimate.png", "events.png", "sensitivity.png"}) {
    if (std::filesystem::exists(out / img)) in.images.push_back(img);
  }
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    if (name != "report.html" && entry.is_regular_file()) in.files.push_back(name);
  }
  std::sort(in.files.begin(), in.files.end());
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  for (const gflags::CommandLineFlagInfo& f : flags) {
    if (f.filename.find("softdob_estimate") == std::string::npos) continue;
    std::string value = f.current_value;
    // A default --gp_input is not what ran when gp.yaml records the GP's input.
    if (f.name == "gp_input" && f.is_default && summary.contains("gp_input")) {
      value = summary["gp_input"].get<std::string>() + " (from the GP file's record)";
    }
    in.flags.push_back({f.name, value, !f.is_default});
  }
  WriteFileAtomic((out / "report.html").string(), ReportHtml(in));
  return true;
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
  const EstimatorSettings settings = SettingsFromFlags();
  std::vector<std::string> warnings;
  EstimatorOptions options = EstimatorOptionsFromSettings(settings, model, &warnings);
  for (const std::string& w : warnings) LOG(WARNING) << w;
  const MotionLog log = ReadEstimatorLog(FLAGS_log, model, settings);
  const nlohmann::json calibration = SetCovariance(model, settings, out, &options);
  std::vector<std::string> change_warnings;
  const std::string change_threshold = ApplyChangeCalibration(settings, &options, &change_warnings);
  for (const std::string& w : change_warnings) LOG(WARNING) << w;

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
  if (!change_threshold.empty()) j["detection"]["change_threshold"] = change_threshold;
  std::vector<TrueContact> contact_list;
  const nlohmann::json contacts = ScoreContacts(est, log, out, &contact_list);
  if (!contacts.is_null()) j["contacts"] = contacts;
  j["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteFileAtomic((out / "summary.json").string(), j.dump(2) + "\n");

  WriteInference(est, out);
  const std::string sensitivity = WriteSensitivity(est, log, layout, table, out);
  const Eigen::MatrixXd localised_force =
      WriteLocalisedForce(est, log, tau_hat, out);
  const bool plotted = WritePlots(est, log, layout, table, localised_force, contact_list, out);
  const bool reported = WriteReport(j, out);
  std::cout << "softdob_estimate: " << log.rows() << " rows, " << est.rejected_samples()
            << " rejected; wrote " << (out / "estimate.csv").string() << ", summary.json"
            << (est.detector() ? ", events.csv (" + std::to_string(est.events().size()) + " events)" : "")
            << (!FLAGS_calibration_log.empty() ? ", covariance.json" : "")
            << (contacts.is_null() ? std::string()
                : contacts["contacts"].get<int>() == 0
                    ? std::string(", contacts.csv (no true contact in the log)")
                    : ", contacts.csv (" + std::to_string(contacts["detected"].get<int>()) + " of " +
                          std::to_string(contacts["contacts"].get<int>()) + " detected)")
            << (est.detector() && options.localise ? ", posterior.csv, localisation_history.csv" : "") << sensitivity
            << (localised_force.rows() > 0 ? ", localised_force.csv" : "")
            << (plotted ? ", estimate.png" + std::string(est.events().empty() ? "" : ", events.png")
                        : " (no plot)")
            << (reported ? ", report.html" : "") << "\n";
  return 0;
}

}  // namespace
}  // namespace softdob

namespace {

// --point is repeatable: its occurrences (--point=A or --point A) become one comma list,
// which gflags (last one wins) then parses.
std::vector<std::string> JoinRepeatedPoints(int argc, char** argv) {
  std::vector<std::string> args;
  std::string points;
  int first = -1;
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    std::string value;
    bool point = false;
    for (const char* f : {"--point=", "-point="}) {
      if (a.rfind(f, 0) == 0) point = true, value = a.substr(std::string(f).size());
    }
    if ((a == "--point" || a == "-point") && i + 1 < argc) point = true, value = argv[++i];
    if (!point) {
      args.push_back(a);
      continue;
    }
    if (first < 0) first = static_cast<int>(args.size()), args.push_back("");
    points += (points.empty() ? "" : ",") + value;
  }
  if (first >= 0) args[first] = "--point=" + points;
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> joined = JoinRepeatedPoints(argc, argv);
  std::vector<char*> args;
  for (std::string& a : joined) args.push_back(a.data());
  args.push_back(nullptr);
  argc = static_cast<int>(joined.size());
  argv = args.data();
  return softdob::RunTool(
      argc, argv, "softdob_estimate",
      "Estimate external forces on a PCC soft robot from a log of q and u with the disturbance\n"
      "observers of Della Santina et al. 2020 (eq. 11: constant gain; eq. 12: variable gain;\n"
      "eq. 14: learned, with a GP of the model error) or a momentum observer on the full\n"
      "dynamics; map them to Cartesian forces at a body point; detect and localise contacts.\n"
      "  softdob_estimate --model=M.yaml --log=log.csv --observer=constant|variable|learned|momentum\n"
      "      [--gamma0=10 --p=10 --weight=10] [--gp=gp.yaml --gp_input=q|qu|u]\n"
      "      [--point=SEG:S ... | --point=all] --out=DIR\n"
      "      [--calibration_log=CONTACT_FREE.csv | --covariance=covariance.json]\n"
      "      [--detector=change --false_event_rate=1 --sensitivity]\n"
      "      [--detector=threshold --false_alarm_rate=0.01 --min_duration=0.2 --min_off_duration=0.5]\n"
      "Writes DIR/estimate.csv (t [s], tau_hat [N], f_hat [N], residual [N], rank, qhat [m],\n"
      "gamma [1/s], correction, status; with detection also tau_hat_var [N^2], f_cov_* [N^2],\n"
      "statistic, above_on, in_contact, change_statistic, release_statistic), DIR/summary.json (steady-state error, peak error\n"
      "before contact, RMSE [N] when the log has tau_ext; detection settings and events),\n"
      "DIR/events.csv (contact events: times [s], peak statistic, peak ||tau_hat|| [N], the\n"
      "localised segment, fraction, point [m], force [N], chi2, residual [N], ambiguity; then\n"
      "the same solution under the predicted covariance: chi2_predicted, dof, p_value,\n"
      "ambiguous_predicted),\n"
      "DIR/posterior.csv (each event's posterior over the body, its credible set),\n"
      "DIR/localisation_history.csv (each event's provisional, refined and final localisation),\n"
      "DIR/localised_force.csv (t, event, segment, s, f0..2 at each event's localised point),\n"
      "DIR/contacts.csv (with --contacts or NAME_contacts.csv beside NAME_log.csv: per true\n"
      "contact its matched event, delay, duration error, segment right, force ratio, direction\n"
      "cosine), DIR/covariance.json (with --calibration_log), DIR/estimate.png and\n"
      "DIR/events.png (gnuplot).\n"
      "Exit status: 0 success, 2 bad input.",
      softdob::Run);
}
