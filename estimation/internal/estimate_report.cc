#include "estimation/internal/estimate_report.h"

#include <glog/logging.h>

#include <sstream>

#include "estimation/estimate_metrics.h"
#include "estimation/estimator_io.h"
#include "problems/internal/gnuplot.h"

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
  if (!info.gp_file.empty()) j.update({{"gp", info.gp_file}, {"gp_input", info.gp_input}});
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

nlohmann::json CalibrationJson(const CovarianceCalibration& c, const std::string& log) {
  return {{"log", log},
          {"samples", c.samples},
          {"hold_windows", c.windows},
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
  return {{"covariance", nlohmann::json::parse(FormatCovarianceJson(*est.options().covariance))},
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

std::string EstimatePlotScript(const EstimatePlot& p, const std::vector<LocalisedEvent>& events) {
  const std::string est = (p.out / "estimate.csv").string();
  const int panels = p.point ? 3 : 2, f_truth_col = 2 + p.nq + p.nu + (p.truth ? p.nq : 0);
  std::ostringstream s;
  s << GnuplotHeader((p.out / "estimate.png").string(), 1000, 330 * panels)
    << "set multiplot layout " << panels << ",1\nset xlabel 't [s]'\nset key outside right\n"
    << "set lmargin 10\nset rmargin 22\nset termoption noenhanced\n";
  // Detected contact events: shaded from start to end, a dotted line at detection.
  for (size_t i = 0; i < events.size(); ++i) {
    const ContactEvent& e = events[i].event;
    s << "set object " << i + 1 << " rect from " << e.t_start << ", graph 0 to " << e.t_end
      << ", graph 1 fc rgb '#ffe0b0' fs solid 0.5 noborder behind\nset arrow " << i + 1
      << " from " << e.t_detect << ", graph 0 to " << e.t_detect
      << ", graph 1 nohead lc rgb '#c06000' dt 3\n";
  }
  // n series of `file` from column col0; titled name0.. (name "f_": f_x, f_y, f_z).
  auto series = [&](const std::string& file, int col0, int n, const std::string& style,
                    const std::string& name, bool first) {
    for (int a = 0; a < n; ++a) {
      const std::string index = name == "f_" ? std::string(1, "xyz"[a]) : std::to_string(a);
      s << (first && a == 0 ? "" : ", ") << "'" << file << "' using 1:" << col0 + a
        << " with lines lw 2" << style << " lc " << a + 1
        << (name.empty() ? std::string(" notitle") : " title '" + name + index + "'");
    }
  };
  s << "set title 'configuration q" << (events.empty() ? "" : " (shaded: detected contacts)")
    << "'\nset ylabel 'q [m]'\nplot ";
  series(p.log_path, 2, p.nq, "", "q", true);
  s << "\nset title 'estimated tau_hat (solid) vs true tau_ext (dashed)'\n"
       "set ylabel 'tau [N]'\nplot ";
  series(est, 2, p.nq, "", "tau_hat", true);
  if (p.truth) series(p.log_path, 2 + p.nq + p.nu, p.nq, " dt 2", "", false);
  if (p.point) {
    s << "\nset title 'Cartesian force at the contact point (solid), true (dashed)'\n"
         "set ylabel 'f [N]'\nplot ";
    series(est, p.f_col, 3, "", "f_", true);
    if (p.f_truth) series(p.log_path, f_truth_col, 3, " dt 2", "", false);
  }
  s << "\nunset multiplot\n";
  return s.str();
}

}  // namespace softdob
