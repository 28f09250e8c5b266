#include "estimation/internal/estimate_report.h"

#include <glog/logging.h>

#include <sstream>

#include "estimation/estimate_metrics.h"
#include "estimation/estimator_io.h"

namespace softdob {
namespace {

std::vector<double> ToVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

nlohmann::json EventJson(const LocalisedEvent& le) {
  const ContactEvent& ev = le.event;
  nlohmann::json j = {{"t_start_s", ev.t_start},       {"t_detect_s", ev.t_detect},
                      {"t_end_s", ev.t_end},           {"t_peak_s", ev.t_peak},
                      {"peak_statistic", ev.peak_statistic},
                      {"peak_tau_norm_N", ev.peak_tau_norm}};
  if (le.localised) {
    const ContactCandidate& b = le.localisation.best;
    j["segment"] = b.segment + 1;
    j["s"] = b.s;
    j["point_m"] = ToVector(b.point);
    j["force_N"] = ToVector(b.force);
    j["chi2"] = b.chi2;
    j["residual_N"] = b.residual_norm;
    j["ambiguous"] = le.localisation.ambiguous;
    // The same solution under the predicted covariance (events.csv's last columns).
    j["chi2_predicted"] = le.predicted.chi2;
    j["dof"] = le.predicted.dof;
    j["p_value"] = le.predicted.p_value;
    j["ambiguous_predicted"] = le.predicted.ambiguous;
    const ContactInference& inf = le.inference;
    nlohmann::json set = nlohmann::json::array();
    for (const ArcInterval& a : inf.credible) set.push_back({{"arc_lo", a.lo}, {"arc_hi", a.hi}, {"mass", a.mass}});
    j["plateau"] = {{"t_from_s", le.load.t_from}, {"t_to_s", le.load.t_to},
                    {"samples", le.load.samples}, {"has_baseline", le.load.has_baseline},
                    {"tau_N", ToVector(le.load.tau)}, {"q", ToVector(le.load.q)}};
    j["credible_set"] = {{"level", inf.level}, {"intervals", set}, {"width_segments", inf.set_width},
                         {"segments", inf.set_segments},
                         {"segment", inf.set_segment >= 0 ? nlohmann::json(inf.set_segment + 1) : nlohmann::json()},
                         {"force_range_N", {inf.force_lo, inf.force_hi}}};
    j["flags"] = {{"multi_segment", (inf.flags & kAmbiguityMultiSegment) != 0},
                  {"wide", (inf.flags & kAmbiguityWide) != 0},
                  {"force_spread", (inf.flags & kAmbiguityForceSpread) != 0}};
    j["inflation"] = inf.inflation;
    j["p_value_inference"] = inf.p_value;
  }
  return j;
}

}  // namespace

nlohmann::json EstimateSummaryJson(const EstimateRunInfo& info, const Estimator& est,
                                   const MotionLog& log, const EstimateCsvLayout& layout,
                                   const Eigen::MatrixXd& table, const Eigen::MatrixXd& tau_hat,
                                   int64_t above_on) {
  const int rows = log.rows(), last = rows - 1;
  nlohmann::json j = {{"model", info.model_file}, {"log", info.log_file},
                      {"observer", info.observer}, {"gamma0_per_s", info.gamma0},
                      {"hold", info.hold},         {"rows", rows}};
  if (!info.gains_file.empty()) j["gains_file"] = info.gains_file;
  j["observer_description"] = est.DescribeObserver();
  // The GP's input as it ran: gp.yaml's record unless --gp_input overrode it.
  if (!info.gp_file.empty()) {
    j.update({{"gp", info.gp_file}, {"gp_input", GpInputName(est.options().gp_inputs.input)}});
  }
  if (est.options().observer == ObserverKind::kVariable) {
    j.update({{"pole_per_s", info.pole}, {"weight_s2_per_m", info.weight}});
  }
  j["rejected_samples"] = est.rejected_samples();
  if (est.options().observer == ObserverKind::kMomentum) {
    j["velocity_filter"] = {{"bandwidth_rad_per_s", est.options().velocity_filter.bandwidth},
                            {"zeta", est.options().velocity_filter.zeta},
                            {"group_delay_s", est.options().velocity_filter.GroupDelay()}};
  } else {
    j["gain_fallback_steps"] = est.observer()->fallback_steps();
  }
  j["t_final_s"] = log.t[last];
  j["tau_hat_final_N"] = ToVector(tau_hat.row(last).transpose());
  const std::vector<BodyPoint>& points = est.options().points;
  const int f0 = layout.first_force_column() - 1;  // 0-based: f_hat0..2, f_residual, f_rank
  const Eigen::Vector3d f_final = table.block(last, f0, 1, 3).transpose();
  // Every body point of estimate.csv, its column prefix and final force (issue 22).
  nlohmann::json all = nlohmann::json::array();
  for (size_t b = 0; b < est.points().size(); ++b) {
    const int c = f0 + 5 * static_cast<int>(b);
    all.push_back({{"segment", est.points()[b].segment + 1}, {"s", est.points()[b].s},
                   {"column_prefix", layout.prefixes()[b]},
                   {"f_hat_final_N", ToVector(table.block(last, c, 1, 3).transpose())}});
  }
  j["points"] = all;
  if (points.size() == 1) {
    j["point"] = {{"segment", points[0].segment + 1}, {"s", points[0].s}};
    j["f_hat_final_N"] = ToVector(f_final);
    j["f_residual_final_N"] = table(last, f0 + 3);
    j["f_rank_final"] = static_cast<int>(table(last, f0 + 4));
  }
  if (est.detector()) {
    j["detection"] = DetectionJson(est, info.covariance_file, double(above_on) / rows);
  }
  const bool truth = log.HasColumns("tau_ext", est.model().nq());
  j["has_ground_truth"] = truth;
  if (truth) {
    const bool f_truth = points.size() == 1 && log.HasColumns("f_ext", 3);
    const Eigen::Vector3d f_ext = f_truth ? Eigen::Vector3d(log.table.Columns("f_ext").row(last).transpose())
                                          : Eigen::Vector3d::Zero();
    j.update(TruthErrorsJson(log.t, tau_hat, log.table.Columns("tau_ext"),
                             f_truth ? &f_final : nullptr, &f_ext));
  }
  return j;
}

nlohmann::json ContactsJson(const std::string& file, const std::vector<TrueContact>& contacts,
                            const std::vector<ScoredEvent>& events, const Evaluation& e,
                            const EvaluationOptions& options) {
  const std::vector<std::string> cols = ContactScoreColumns();
  const Eigen::MatrixXd table = ContactScoreTable(contacts, events, e);
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < table.rows(); ++r) {
    nlohmann::json row;
    for (size_t c = 0; c < cols.size(); ++c) row[cols[c]] = table(r, c);
    row["kind"] = contacts[r].kind;
    row["status"] = MatchStatusName(e.matches[r].status);
    for (const char* k : {"contact", "segment", "event"}) row[k] = static_cast<int>(row[k].get<double>());
    for (const char* k : {"localised", "segment_right", "force_scored"}) row[k] = row[k].get<double>() != 0.0;
    rows.push_back(row);
  }
  return {{"file", file},
          {"onset_tolerance_s", options.onset_tolerance},
          {"min_true_force_N", options.min_true_force},
          {"contacts", e.contacts},
          {"detected", e.detected},
          {"masked", e.masked},
          {"missed", e.contacts - e.detected - e.masked},
          {"detection_rate", e.detection_rate},
          {"events", e.events},
          {"false_events", e.false_events},
          {"extra_events", e.extra_events},
          {"localised", e.localised},
          {"segment_accuracy", e.segment_accuracy},
          {"median_delay_s", e.delays.empty() ? nlohmann::json() : nlohmann::json(Median(e.delays))},
          {"per_contact", rows}};
}

std::vector<ScoredEvent> ScoredEventsOf(const std::vector<LocalisedEvent>& events, bool localised) {
  CsvTable t;
  t.path = "events.csv";
  t.columns = EventTableColumns(localised);
  t.data = EventTable(events, localised);
  for (int r = 0; r < t.rows(); ++r) t.lines.push_back(r + 2);
  std::vector<ScoredEvent> scored = EventsFromTable(t);
  for (size_t i = 0; i < scored.size() && localised; ++i) {
    if (!scored[i].has_inference) continue;
    scored[i].credible.clear();
    for (const ArcInterval& a : events[i].inference.credible) scored[i].credible.push_back({a.lo, a.hi});
  }
  return scored;
}

nlohmann::json CalibrationJson(const CovarianceCalibration& c, const std::string& log) {
  return {{"log", log},
          {"samples", c.samples},
          {"hold_windows", c.windows},
          {"holds", c.holds},
          {"longest_hold_s", c.longest_hold},
          {"hold_required_s", c.hold_settle_time + c.min_window},
          {"hold_settle_s", c.hold_settle_time},
          {"min_window_s", c.min_window},
          {"short_hold_time_s", c.short_hold_time},
          {"u_tolerance", c.u_tolerance},
          {"window_time_s", c.window_time},
          {"trace_noise_N2", c.noise_cov.trace()},
          {"trace_mean_gp_N2", c.mean_gp_cov.trace()},
          {"trace_model_error_N2", c.model.model_error.trace()},
          {"trace_second_moment_N2", c.second_moment.trace()},
          {"clipped_trace_N2", c.clipped_trace},
          {"motion_term", c.model.has_motion_term()},
          {"motion_time_s", c.motion_time},
          {"required_motion_time_s", c.required_motion_time}};
}

nlohmann::json DetectionJson(const Estimator& est, const std::string& covariance_file,
                             double fraction_above_on) {
  CHECK(est.detector() != nullptr) << "an estimator without detection";
  const DetectorOptions& d = est.options().detector;
  nlohmann::json events = nlohmann::json::array();
  for (const LocalisedEvent& le : est.events()) events.push_back(EventJson(le));
  nlohmann::json j = {{"covariance", nlohmann::json::parse(FormatCovarianceJson(*est.options().covariance))},
          {"covariance_file", covariance_file},
          {"false_alarm_rate", d.false_alarm_rate},
          {"false_alarm_rate_definition",
           "per-sample probability that a contact-free sample exceeds the ON threshold (not "
           "the rate of declared events)"},
          {"on_threshold", est.detector()->on_threshold()},
          {"off_threshold", est.detector()->off_threshold()},
          {"min_duration_s", d.min_duration},
          {"min_off_duration_s", d.min_off_duration},
          {"fraction_above_on", fraction_above_on},
          {"events", events}};
  if (est.options().localise) {
    const LocalisationOptions& L = est.options().localisation;
    const ContactInferenceOptions& I = est.options().inference;
    const ContactLoadOptions& C = est.options().contact_load;
    j["localisation"] = {{"covariance", LocalisationCovarianceName(est.options().localisation_covariance)},
                         {"force_model", I.free_force ? "free 3-D" : "normal to the backbone"},
                         {"friction", I.friction},
                         {"model_error_kappa", I.model_error},
                         {"cells_per_segment", I.cells},
                         {"credible_level", I.level},
                         {"max_width_segments", I.max_width},
                         {"max_force_spread", I.max_force_spread},
                         {"plateau_fractions", {C.settle_fraction, C.release_fraction}},
                         {"refine_interval_s", C.refine_interval},
                         {"ambiguity_chi2", L.ambiguity_chi2},
                         {"min_separation_segments", L.min_separation}};
  }
  return j;
}

nlohmann::json TruthErrorsJson(const Eigen::VectorXd& t, const Eigen::MatrixXd& tau_hat,
                               const Eigen::MatrixXd& tau_ext, const Eigen::Vector3d* f_final,
                               const Eigen::Vector3d* f_ext_final) {
  const EstimateErrors e = CalcEstimateErrors(t, tau_hat, tau_ext);
  nlohmann::json j;
  j["contact_time_s"] = e.has_contact ? nlohmann::json(e.contact_time) : nlohmann::json();
  j["steady_state_error_N"] = e.steady_state_error;
  j["steady_state_error_relative"] = e.steady_state_error_relative;
  j["peak_error_before_contact_N"] = e.peak_error_before_contact;
  j["rmse_N"] = e.rmse;
  j["rmse_per_component_N"] = ToVector(e.rmse_per_component);
  if (f_final && f_ext_final) j["f_error_final_N"] = (*f_final - *f_ext_final).norm();
  return j;
}

}  // namespace softdob
