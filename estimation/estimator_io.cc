#include "estimation/estimator_io.h"

#include <glog/logging.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "problems/errors.h"

namespace softdob {
namespace {

nlohmann::json MatrixJson(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(m.cols());
    for (Eigen::Index c = 0; c < m.cols(); ++c) row[c] = m(r, c);
    rows.push_back(row);
  }
  return rows;
}

// A rows x cols matrix from an array of rows (InputError naming field[r][c] otherwise).
Eigen::MatrixXd JsonMatrix(const nlohmann::json& j, int rows, int cols, const std::string& file,
                           const std::string& field) {
  if (!j.is_array() || static_cast<int>(j.size()) != rows) {
    throw InputError(file, 0, field, "expected " + std::to_string(rows) + " rows");
  }
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    if (!j[r].is_array() || static_cast<int>(j[r].size()) != cols) {
      throw InputError(file, 0, field + "[" + std::to_string(r) + "]",
                       "expected " + std::to_string(cols) + " numbers, got " +
                           std::to_string(j[r].is_array() ? j[r].size() : 0));
    }
    for (int c = 0; c < cols; ++c) {
      if (!j[r][c].is_number()) {
        throw InputError(file, 0, field + "[" + std::to_string(r) + "][" + std::to_string(c) + "]",
                         "not a number");
      }
      m(r, c) = j[r][c].get<double>();
    }
  }
  return m;
}

nlohmann::json ParseJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the covariance file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, "", std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

BodyPoint ParseBodyPoint(const std::string& text, int num_segments, const std::string& field) {
  auto bad = [&](const std::string& why) {
    return InputError("", 0, field, "expected SEG:S with SEG in 1.." +
                                        std::to_string(num_segments) +
                                        " and S in [0, 1], got '" + text + "': " + why);
  };
  const size_t colon = text.find(':');
  if (colon == std::string::npos) throw bad("no ':'");
  const std::string seg = text.substr(0, colon), s = text.substr(colon + 1);
  size_t used_seg = 0, used_s = 0;
  int segment = 0;
  double frac = 0.0;
  try {
    segment = std::stoi(seg, &used_seg);
    if (used_seg != seg.size()) throw bad("SEG is not an integer");
    frac = std::stod(s, &used_s);
  } catch (const std::invalid_argument&) {
    throw bad("not a number");
  } catch (const std::out_of_range&) {
    throw bad("out of range");
  }
  if (used_s != s.size()) throw bad("S is not a number");
  if (segment < 1 || segment > num_segments) throw bad("SEG out of range");
  if (!(frac >= 0.0 && frac <= 1.0)) throw bad("S out of range");
  return {segment - 1, frac};
}

std::vector<BodyPoint> ParseBodyPoints(const std::string& text, int num_segments,
                                       const std::string& field) {
  if (text.empty() || text == "all") return {};
  std::vector<BodyPoint> points;
  size_t begin = 0;
  while (begin <= text.size()) {
    const size_t comma = std::min(text.find(',', begin), text.size());
    points.push_back(ParseBodyPoint(text.substr(begin, comma - begin), num_segments, field));
    begin = comma + 1;
  }
  return points;
}

std::vector<std::string> ForceColumnPrefixes(bool tips, int points) {
  std::vector<std::string> p(points);
  for (int b = 0; b < points; ++b) {
    if (tips) {
      p[b] = "tip" + std::to_string(b + 1) + "_";
    } else if (points > 1) {
      p[b] = "point" + std::to_string(b + 1) + "_";
    }
  }
  return p;
}

namespace {

double JsonNumber(const nlohmann::json& j, const char* key, const std::string& path, const std::string& field) {
  if (!j.contains(key) || !j[key].is_number()) throw InputError(path, 0, field + "." + key, "missing or not a number");
  return j[key].get<double>();
}

// covariance.json's change_calibration: the change test's event counts against its threshold.
ChangeCalibration ReadChangeCalibration(const nlohmann::json& j, const std::string& path) {
  const std::string f = "change_calibration";
  if (!j.is_object()) throw InputError(path, 0, f, "expected an object");
  ChangeCalibration c;
  c.minutes = JsonNumber(j, "minutes", path, f);
  c.motion_minutes = JsonNumber(j, "motion_minutes", path, f);
  c.motion_settle = JsonNumber(j, "motion_settle_s", path, f);
  c.block = JsonNumber(j, "block_s", path, f);
  c.min_window = JsonNumber(j, "min_window_s", path, f);
  c.max_window = JsonNumber(j, "max_window_s", path, f);
  c.reference_window = JsonNumber(j, "reference_window_s", path, f);
  c.min_reference = JsonNumber(j, "min_reference_s", path, f);
  c.release_threshold = JsonNumber(j, "release_threshold", path, f);
  c.level_time = JsonNumber(j, "level_time_s", path, f);
  c.inputs = static_cast<int>(JsonNumber(j, "inputs", path, f));
  const nlohmann::json* h = j.contains("thresholds") ? &j["thresholds"] : nullptr;
  const nlohmann::json* n = j.contains("counts") ? &j["counts"] : nullptr;
  const nlohmann::json* m = j.contains("motion_counts") ? &j["motion_counts"] : nullptr;
  if (!h || !n || !m || !h->is_array() || !n->is_array() || !m->is_array() || h->size() != n->size() ||
      h->size() != m->size() || h->size() < 2) {
    throw InputError(path, 0, f, "thresholds, counts and motion_counts: expected arrays of the same length (>= 2)");
  }
  auto count = [&](const nlohmann::json& v) { return v.is_number_integer() && v.get<int>() >= 0; };
  for (size_t i = 0; i < h->size(); ++i) {
    if (!(*h)[i].is_number() || !count((*n)[i]) || !count((*m)[i]) ||
        (i > 0 && !((*h)[i].get<double>() > c.thresholds.back()))) {
      throw InputError(path, 0, f, "entry " + std::to_string(i) + ": thresholds must increase, counts be integers >= 0");
    }
    c.thresholds.push_back((*h)[i].get<double>());
    c.counts.push_back((*n)[i].get<int>());
    c.motion_counts.push_back((*m)[i].get<int>());
  }
  if (!(c.minutes >= 0.0 && c.motion_minutes >= 0.0 && c.minutes + c.motion_minutes > 0.0)) {
    throw InputError(path, 0, f + ".minutes", "minutes and motion_minutes must be >= 0, not both 0");
  }
  if (!j.contains("load_model")) throw InputError(path, 0, f + ".load_model", "missing");
  const int rows = static_cast<int>(j["load_model"].is_array() ? j["load_model"].size() : 0);
  c.load_model = JsonMatrix(j["load_model"], rows, 1, path, f + ".load_model");
  if (!j.contains("white_noise_N2") || !j["white_noise_N2"].is_array()) {
    throw InputError(path, 0, f + ".white_noise_N2", "missing or not an array");
  }
  const nlohmann::json& v = j["white_noise_N2"];
  c.white_noise.resize(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_number() || !(v[i].get<double>() >= 0.0)) {
      throw InputError(path, 0, f + ".white_noise_N2", "entry " + std::to_string(i) + ": expected a number >= 0");
    }
    c.white_noise[static_cast<Eigen::Index>(i)] = v[i].get<double>();
  }
  return c;
}

}  // namespace

TauCovarianceModel ReadCovarianceFile(const std::string& path, int nq) {
  const nlohmann::json j = ParseJsonFile(path);
  if (!j.is_object()) throw InputError(path, 0, "", "expected a JSON object");
  for (const char* key : {"gamma_per_s", "noise_intensity_N2s", "model_error_N2"}) {
    if (!j.contains(key)) throw InputError(path, 0, key, "missing");
  }
  if (!j["gamma_per_s"].is_number()) throw InputError(path, 0, "gamma_per_s", "not a number");
  TauCovarianceModel m;
  m.gamma = j["gamma_per_s"].get<double>();
  m.noise_intensity = JsonMatrix(j["noise_intensity_N2s"], nq, nq, path, "noise_intensity_N2s");
  m.model_error = JsonMatrix(j["model_error_N2"], nq, nq, path, "model_error_N2");
  if (j.contains("use_gp_variance")) {
    if (!j["use_gp_variance"].is_boolean()) {
      throw InputError(path, 0, "use_gp_variance", "not a boolean");
    }
    m.use_gp_variance = j["use_gp_variance"].get<bool>();
  }
  if (j.contains("gp_variance_scale")) {
    if (!j["gp_variance_scale"].is_number()) {
      throw InputError(path, 0, "gp_variance_scale", "not a number");
    }
    m.gp_variance_scale = j["gp_variance_scale"].get<double>();
  }
  if (j.contains("motion_gain")) {  // nq x 2: [c_v N^2 s^2/m^2, c_a N^2 s^4/m^2]
    m.motion_gain = JsonMatrix(j["motion_gain"], nq, 2, path, "motion_gain");
    for (const char* key : {"motion_filter_bandwidth_rad_per_s", "motion_filter_zeta"}) {
      if (!j.contains(key) || !j[key].is_number()) {
        throw InputError(path, 0, key, "missing or not a number (needed with motion_gain)");
      }
    }
    if (j.contains("motion_floor")) {
      const nlohmann::json& f = j["motion_floor"];
      if (!f.is_array() || f.size() != 2 || !f[0].is_number() || !f[1].is_number()) {
        throw InputError(path, 0, "motion_floor", "expected 2 numbers [m^2/s^2, m^2/s^4]");
      }
      m.motion_floor = Eigen::Vector2d(f[0].get<double>(), f[1].get<double>());
    }
    m.motion_filter.bandwidth = j["motion_filter_bandwidth_rad_per_s"].get<double>();
    m.motion_filter.zeta = j["motion_filter_zeta"].get<double>();
  }
  if (j.contains("change_calibration")) {
    m.change = ReadChangeCalibration(j["change_calibration"], path);
    if (m.change.white_noise.size() != nq || m.change.load_model.rows() != nq) {
      throw InputError(path, 0, "change_calibration.white_noise_N2", "expected " + std::to_string(nq) + " entries");
    }
  }
  if (std::string e; !m.IsValid(&e)) {
    const std::string field = e.substr(0, e.find(':'));  // IsValid names the field first
    throw InputError(path, 0, field, e);
  }
  return m;
}

std::string FormatCovarianceJson(const TauCovarianceModel& m) {
  nlohmann::json j = {{"gamma_per_s", m.gamma},
                            {"noise_intensity_N2s", MatrixJson(m.noise_intensity)},
                            {"model_error_N2", MatrixJson(m.model_error)},
                            {"use_gp_variance", m.use_gp_variance},
                            {"gp_variance_scale", m.gp_variance_scale}};
  if (m.has_motion_term()) {
    j["motion_gain"] = MatrixJson(m.motion_gain);
    j["motion_gain_units"] = "per coordinate [c_v N^2 s^2/m^2, c_a N^2 s^4/m^2]";
    j["motion_floor"] = {m.motion_floor[0], m.motion_floor[1]};
    j["motion_filter_bandwidth_rad_per_s"] = m.motion_filter.bandwidth;
    j["motion_filter_zeta"] = m.motion_filter.zeta;
  }
  if (!m.change.empty()) {
    const ChangeCalibration& c = m.change;
    j["change_calibration"] = {{"minutes", c.minutes},
                               {"motion_minutes", c.motion_minutes},
                               {"motion_settle_s", c.motion_settle},
                               {"motion_counts", c.motion_counts},
                               {"block_s", c.block},
                               {"min_window_s", c.min_window},
                               {"max_window_s", c.max_window},
                               {"reference_window_s", c.reference_window},
                               {"min_reference_s", c.min_reference},
                               {"release_threshold", c.release_threshold},
                               {"level_time_s", c.level_time},
                               {"white_noise_N2", std::vector<double>(c.white_noise.data(),
                                                                       c.white_noise.data() + c.white_noise.size())},
                               {"load_model", MatrixJson(c.load_model)},
                               {"load_model_units", "per coordinate [c0 N^2]"},
                               {"inputs", c.inputs},
                               {"thresholds", c.thresholds},
                               {"counts", c.counts}};
  }
  return j.dump(2) + "\n";
}

EstimateCsvLayout::EstimateCsvLayout(const Estimator& estimator)
    : nq_(estimator.model().nq()), covariance_(estimator.options().covariance.has_value()),
      change_(covariance_ && estimator.options().detector.method == DetectionMethod::kChange) {
  const int blocks = static_cast<int>(estimator.points().size());
  prefixes_ = ForceColumnPrefixes(estimator.options().points.empty(), blocks);
  auto prefix = [&](int b) { return prefixes_[b]; };
  std::vector<std::string>& cols = columns_;
  cols = {"t"};
  for (int a = 0; a < nq_; ++a) cols.push_back("tau_hat" + std::to_string(a));
  first_force_column_ = static_cast<int>(cols.size()) + 1;
  for (int b = 0; b < blocks; ++b) {
    for (int c = 0; c < 3; ++c) cols.push_back(prefix(b) + "f_hat" + std::to_string(c));
    cols.push_back(prefix(b) + "f_residual");
    cols.push_back(prefix(b) + "f_rank");
  }
  for (int a = 0; a < nq_; ++a) cols.push_back("qhat" + std::to_string(a));
  for (const char* c : {"gamma", "correction", "status"}) cols.push_back(c);
  if (!covariance_) return;
  for (int a = 0; a < nq_; ++a) cols.push_back("tau_hat_var" + std::to_string(a));
  for (int b = 0; b < blocks; ++b) {
    for (const char* e : {"xx", "xy", "xz", "yy", "yz", "zz"}) {
      cols.push_back(prefix(b) + "f_cov_" + e);
    }
  }
  for (const char* c : {"statistic", "above_on", "in_contact"}) cols.push_back(c);
  if (change_) {
    for (const char* c : {"change_statistic", "release_statistic"}) cols.push_back(c);
  }
}

void EstimateCsvLayout::Fill(const EstimatorOutput& out, double* row) const {
  CHECK(out.estimate != nullptr) << "Fill before the first Update";
  const Estimate& e = *out.estimate;
  int c = 0;
  row[c++] = out.t;
  for (int a = 0; a < nq_; ++a) row[c++] = e.tau_hat[a];
  for (const CartesianForce& f : out.forces) {
    for (int i = 0; i < 3; ++i) row[c++] = f.force[i];
    row[c++] = f.residual_norm;
    row[c++] = f.rank;
  }
  for (int a = 0; a < nq_; ++a) row[c++] = e.qhat[a];
  row[c++] = e.gamma;
  row[c++] = e.correction;
  row[c++] = static_cast<int>(out.status);
  if (covariance_) {
    for (int a = 0; a < nq_; ++a) row[c++] = out.tau_cov(a, a);
    for (const Eigen::Matrix3d& cf : out.force_cov) {
      for (const auto& [i, j] : {std::pair{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}}) {
        row[c++] = cf(i, j);
      }
    }
    row[c++] = out.detection.statistic;
    row[c++] = out.detection.above_on;
    row[c++] = out.detection.in_contact;
    if (change_) {
      row[c++] = out.detection.change_statistic;
      row[c++] = out.detection.release_statistic;
    }
  }
  CHECK_EQ(c, static_cast<int>(columns_.size()));
}

std::vector<std::string> EventTableColumns(bool localised) {
  std::vector<std::string> cols = {"event",  "t_start",        "t_detect",      "t_end",
                                   "t_peak", "peak_statistic", "peak_tau_norm", "max_tau_norm"};
  if (localised) {
    for (const char* c : {"segment", "s", "p0", "p1", "p2", "f0", "f1", "f2", "f_norm", "chi2",
                          "residual", "ambiguous", "runner_up_segment", "runner_up_s",
                          "runner_up_chi2", "chi2_predicted", "dof", "p_value",
                          "ambiguous_predicted", "t_plateau_from", "t_plateau_to",
                          "plateau_samples", "has_baseline", "flags", "set_lo", "set_hi",
                          "set_width", "set_segment", "f_lo", "f_hi", "inflation",
                          "p_value_inference"}) {
      cols.push_back(c);
    }
  }
  return cols;
}

Eigen::MatrixXd EventTable(const std::vector<LocalisedEvent>& events, bool localised) {
  const int ncols = static_cast<int>(EventTableColumns(localised).size());
  Eigen::MatrixXd t(events.size(), ncols);
  for (size_t i = 0; i < events.size(); ++i) {
    const ContactEvent& ev = events[i].event;
    int c = 0;
    for (double v : {double(i + 1), ev.t_start, ev.t_detect, ev.t_end, ev.t_peak,
                     ev.peak_statistic, ev.peak_tau_norm, ev.max_tau_norm}) {
      t(i, c++) = v;
    }
    if (!localised) continue;
    CHECK(events[i].localised) << "event " << i + 1 << " was not localised";
    const Localisation& L = events[i].localisation;
    const ContactCandidate& b = L.best;
    for (double v : {double(b.segment + 1), b.s, b.point.x(), b.point.y(), b.point.z(),
                     b.force.x(), b.force.y(), b.force.z(), b.force.norm(), b.chi2,
                     b.residual_norm, double(L.ambiguous), double(L.runner_up.segment + 1),
                     L.runner_up.s, L.runner_up.chi2}) {
      t(i, c++) = v;
    }
    const LocalisationScore& p = events[i].predicted;
    for (double v : {p.chi2, double(p.dof), p.p_value, double(p.ambiguous)}) {
      t(i, c++) = v;
    }
    const ContactLoad& load = events[i].load;
    const ContactInference& inf = events[i].inference;
    const double set_lo = inf.credible.empty() ? 0.0 : inf.credible.front().lo;
    const double set_hi = inf.credible.empty() ? 0.0 : inf.credible.back().hi;
    for (double v : {load.t_from, load.t_to, double(load.samples), double(load.has_baseline),
                     double(inf.flags), set_lo, set_hi, inf.set_width, double(inf.set_segment + 1),
                     inf.force_lo, inf.force_hi, inf.inflation, inf.p_value}) {
      t(i, c++) = v;
    }
  }
  return t;
}

std::vector<std::string> PosteriorTableColumns() {
  return {"event", "segment", "s", "arc_lo", "arc_hi", "chi2", "cost", "posterior", "f_norm", "in_set"};
}

Eigen::MatrixXd PosteriorTable(const std::vector<LocalisedEvent>& events) {
  Eigen::Index rows = 0;
  for (const LocalisedEvent& e : events) rows += e.localised ? e.inference.cells.size() : 0;
  Eigen::MatrixXd t(rows, 10);
  Eigen::Index r = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    if (!events[i].localised) continue;
    const std::vector<PosteriorCell>& cells = events[i].inference.cells;
    // Uniform cells: cell k of a segment spans [k, k + 1] / m.
    const double half = 0.5 * (cells.back().segment + 1) / static_cast<double>(cells.size());
    for (const PosteriorCell& c : cells) {
      t.row(r++) << double(i + 1), double(c.segment + 1), c.s, c.segment + c.s - half,
          c.segment + c.s + half, c.chi2, c.cost, c.posterior, c.force.norm(), double(c.in_set);
    }
  }
  return t;
}

std::vector<std::string> LocalisationHistoryColumns() {
  return {"event", "t", "t_from", "t_to", "segment", "s", "p0", "p1", "p2",
          "f0", "f1", "f2", "f_norm", "set_width", "flags", "final"};
}

Eigen::MatrixXd LocalisationHistoryTable(const std::vector<LocalisedEvent>& events) {
  Eigen::Index rows = 0;
  for (const LocalisedEvent& e : events) rows += e.history.size();
  Eigen::MatrixXd t(rows, 16);
  Eigen::Index r = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    for (const LocalisedForceSample& h : events[i].history) {
      t.row(r++) << double(i + 1), h.t, h.t_from, h.t_to, double(h.segment + 1), h.s,
          h.point.transpose(), h.force.transpose(), h.force.norm(), h.set_width, double(h.flags),
          double(h.final);
    }
  }
  return t;
}

}  // namespace softdob
