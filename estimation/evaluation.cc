#include "estimation/evaluation.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "problems/errors.h"
#include "problems/kinematics.h"

namespace softdob {
namespace {

// Positions 0..n-1 ordered by key(i), ties in list order.
template <typename Key>
std::vector<int> StableOrder(int n, Key key) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  return order;
}

bool StartsIn(const ScoredEvent& e, const TrueContact& c, double tol) {
  return c.t_on - tol <= e.t_start && e.t_start <= c.t_off;
}

// The truth sample nearest to t (ties: the earlier); t_truth non-empty and increasing.
Eigen::Index NearestSample(const Eigen::VectorXd& t_truth, double t) {
  const double* begin = t_truth.data();
  const double* end = begin + t_truth.size();
  const Eigen::Index k = std::lower_bound(begin, end, t) - begin;  // first >= t
  if (k == 0) return 0;
  if (k == t_truth.size()) return k - 1;
  return (t - t_truth[k - 1] <= t_truth[k] - t) ? k - 1 : k;
}

// The mean truth force over [t0, t1] (the nearest sample when none lies inside).
Eigen::Vector3d MeanTruthForce(const Eigen::VectorXd& t, const Eigen::MatrixXd& f, double t0,
                               double t1) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (t[k] < t0 || t[k] > t1) continue;
    sum += f.row(k).transpose();
    ++n;
  }
  if (n == 0) return f.row(NearestSample(t, 0.5 * (t0 + t1))).transpose();
  return sum / n;
}


// Assigns each contact (in t_on order) its match, or its masking event, by the header's rules.
void MatchContacts(const std::vector<TrueContact>& contacts, const std::vector<ScoredEvent>& events,
                   double tol, Evaluation* ev) {
  const int nc = static_cast<int>(contacts.size());
  const int ne = static_cast<int>(events.size());
  const std::vector<int> by_start = StableOrder(ne, [&](int i) { return events[i].t_start; });
  for (int ci : StableOrder(nc, [&](int i) { return contacts[i].t_on; })) {
    const TrueContact& c = contacts[ci];
    EventMatch& m = ev->matches[ci];
    m.contact = ci;
    bool any_starts = false;
    for (int ei : by_start) {
      const ScoredEvent& e = events[ei];
      if (!StartsIn(e, c, tol)) continue;
      any_starts = true;
      if (ev->event_contact[ei] >= 0) continue;  // taken by an earlier contact
      ev->event_contact[ei] = ci;
      m.event = ei;
      m.status = MatchStatus::kDetected;
      // delay = t_detect - t_on, duration error = t_end - t_off.
      m.delay = e.t_detect - c.t_on;
      m.duration_error = e.t_end - c.t_off;
      break;
    }
    if (m.event >= 0 || any_starts) continue;
    for (int ei : by_start) {
      const ScoredEvent& e = events[ei];
      if (e.t_start < c.t_on - tol && e.t_end >= c.t_on) {
        m.status = MatchStatus::kMasked;
        m.masked_by = ei;
        break;
      }
    }
  }
}

// The localisation and force figures of one detected contact.
void ScoreLocalisation(const TrueContact& c, const ScoredEvent& e, const Eigen::VectorXd& t_truth,
                       const Eigen::MatrixXd& f_truth, const EvaluationOptions& options,
                       EventMatch* m) {
  if (!e.localised || (options.skip_ambiguous && e.ambiguous)) return;
  m->localised = true;
  m->segment_hit = e.segment == c.segment;
  // Arc coordinate along the body [segment lengths]: (segment - 1) + s.
  const double arc_true = c.segment - 1 + c.s;
  m->arc_error = std::abs((e.segment - 1 + e.s) - arc_true);
  if (e.has_inference) {
    m->set_scored = true;
    m->flagged = e.flags != 0;
    m->one_segment = e.set_segment > 0;
    for (const auto& [lo, hi] : e.credible) m->covered |= arc_true >= lo - 1e-9 && arc_true <= hi + 1e-9;
  }
  if (t_truth.size() == 0) return;
  const Eigen::Vector3d f_true =
      e.has_inference ? MeanTruthForce(t_truth, f_truth, e.t_plateau_from, e.t_plateau_to)
                      : Eigen::Vector3d(f_truth.row(NearestSample(t_truth, e.t_peak)).transpose());
  const double n_true = f_true.norm();
  if (!(n_true >= options.min_true_force) || n_true == 0.0) return;
  const double n_hat = e.force.norm();
  m->force_scored = true;
  m->force_ratio = n_hat / n_true;
  m->direction_cosine = n_hat > 0.0 ? e.force.dot(f_true) / (n_hat * n_true) : 0.0;
}

// Rates from the counts (0 over empty sets).
void UpdateRates(Evaluation* ev) {
  ev->missed = ev->contacts - ev->detected - ev->masked;
  ev->detection_rate = ev->contacts > 0 ? double(ev->detected) / ev->contacts : 0.0;
  ev->segment_accuracy = ev->localised > 0 ? double(ev->segment_hits) / ev->localised : 0.0;
  ev->false_events_per_minute =
      ev->observed_minutes > 0.0 ? ev->false_events / ev->observed_minutes : 0.0;
  ev->free_share_in_events = ev->free_seconds > 0.0 ? ev->free_seconds_in_events / ev->free_seconds : 0.0;
}

// Evaluation::free_seconds and free_seconds_in_events over the samples of t: the interval
// [t_{k-1}, t_k] counts by its end sample.
void ScoreFreeTime(const std::vector<TrueContact>& contacts, const std::vector<ScoredEvent>& events,
                   const Eigen::VectorXd& t, Evaluation* ev) {
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    const double tk = t[k], dt = t[k] - t[k - 1];
    const bool touched = std::any_of(contacts.begin(), contacts.end(),
                                     [&](const TrueContact& c) { return tk >= c.t_on && tk <= c.t_off; });
    if (touched) continue;
    ev->free_seconds += dt;
    const bool inside = std::any_of(events.begin(), events.end(),
                                    [&](const ScoredEvent& e) { return tk >= e.t_start && tk <= e.t_end; });
    if (inside) ev->free_seconds_in_events += dt;
  }
}

template <typename T>
void Append(const std::vector<T>& from, std::vector<T>* to) {
  to->insert(to->end(), from.begin(), from.end());
}

// An integer >= 1 in a cell (segment ids, contact ids).
int PositiveInt(const CsvTable& table, int row, const std::string& column) {
  const double v = table.data(row, table.ColumnIndex(column));
  if (v < 1.0 || v != std::floor(v) || v > 1e9) {
    throw InputError(table.path, table.lines[row], column,
                     "expected an integer >= 1, got " + std::to_string(v));
  }
  return static_cast<int>(v);
}

double Fraction(const CsvTable& table, int row, const std::string& column) {
  const double v = table.data(row, table.ColumnIndex(column));
  if (!(v >= 0.0 && v <= 1.0)) {
    throw InputError(table.path, table.lines[row], column,
                     "expected a fraction in [0, 1], got " + std::to_string(v));
  }
  return v;
}

// Throws InputError naming the first of `names` missing from the header.
void RequireColumns(const CsvTable& table, const std::vector<std::string>& names) {
  for (const std::string& n : names) {
    if (table.ColumnIndex(n) < 0) {
      throw InputError(table.path, 1, n, "required column is missing from the header");
    }
  }
}

Eigen::Vector3d Row3(const CsvTable& table, int row, const std::string& prefix) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = table.data(row, table.ColumnIndex(prefix + std::to_string(i)));
  return v;
}

// The localisation columns of events.csv row r into e.
void ReadLocalisation(const CsvTable& table, int r, ScoredEvent* e) {
  e->localised = true;
  e->segment = PositiveInt(table, r, "segment");
  e->s = Fraction(table, r, "s");
  e->point = Row3(table, r, "p");
  e->force = Row3(table, r, "f");
  e->chi2 = table.data(r, table.ColumnIndex("chi2"));
  e->residual = table.data(r, table.ColumnIndex("residual"));
  const double a = table.data(r, table.ColumnIndex("ambiguous"));
  if (a != 0.0 && a != 1.0) {
    throw InputError(table.path, table.lines[r], "ambiguous",
                     "expected 0 or 1, got " + std::to_string(a));
  }
  e->ambiguous = a == 1.0;
  if (table.ColumnIndex("flags") < 0) return;
  RequireColumns(table, {"t_plateau_from", "t_plateau_to", "set_lo", "set_hi", "set_width",
                         "set_segment", "f_lo", "f_hi"});
  auto cell = [&](const char* c) { return table.data(r, table.ColumnIndex(c)); };
  e->has_inference = true;
  e->t_plateau_from = cell("t_plateau_from");
  e->t_plateau_to = cell("t_plateau_to");
  e->flags = static_cast<int>(cell("flags"));
  e->set_width = cell("set_width");
  e->set_segment = static_cast<int>(cell("set_segment"));
  e->f_lo = cell("f_lo");
  e->f_hi = cell("f_hi");
  e->credible = {{cell("set_lo"), cell("set_hi")}};
  if (e->t_plateau_to < e->t_plateau_from) {
    throw InputError(table.path, table.lines[r], "t_plateau_to", "before t_plateau_from");
  }
}

}  // namespace

int ContactKindCode(const std::string& kind) {
  if (kind == "push") return 0;
  if (kind == "pole") return 1;
  if (kind == "table") return 2;
  return -1;
}

std::string ContactKindName(int code) {
  switch (code) {
    case 0:
      return "push";
    case 1:
      return "pole";
    case 2:
      return "table";
    default:
      return "";
  }
}

bool EvaluationOptions::IsValid(std::string* error) const {
  if (!(onset_tolerance >= 0.0 && std::isfinite(onset_tolerance))) {
    *error = "onset_tolerance must be finite and >= 0, got " + std::to_string(onset_tolerance);
    return false;
  }
  if (!(min_true_force >= 0.0 && std::isfinite(min_true_force))) {
    *error = "min_true_force must be finite and >= 0, got " + std::to_string(min_true_force);
    return false;
  }
  return true;
}

Evaluation EvaluateEvents(const std::vector<TrueContact>& contacts,
                          const std::vector<ScoredEvent>& events, const Eigen::VectorXd& t_truth,
                          const Eigen::MatrixXd& f_truth, const EvaluationOptions& options) {
  std::string error;
  CHECK(options.IsValid(&error)) << error;
  CHECK_EQ(f_truth.rows(), t_truth.size()) << "f_truth rows: expected " << t_truth.size();
  CHECK(f_truth.cols() == 3 || t_truth.size() == 0)
      << "f_truth columns: expected 3, got " << f_truth.cols();
  const double tol = options.onset_tolerance;
  Evaluation ev;
  ev.contacts = static_cast<int>(contacts.size());
  ev.events = static_cast<int>(events.size());
  ev.matches.resize(contacts.size());
  ev.event_contact.assign(events.size(), -1);
  ev.event_false.assign(events.size(), false);
  MatchContacts(contacts, events, tol, &ev);
  // Per-contact lists in t_on order.
  for (int ci : StableOrder(ev.contacts, [&](int i) { return contacts[i].t_on; })) {
    EventMatch& m = ev.matches[ci];
    if (m.status == MatchStatus::kMasked) ++ev.masked;
    if (m.status != MatchStatus::kDetected) continue;
    ++ev.detected;
    ev.delays.push_back(m.delay);
    ev.duration_errors.push_back(m.duration_error);
    const ScoredEvent& e = events[m.event];
    ev.ambiguous += e.localised && e.ambiguous;
    ScoreLocalisation(contacts[ci], e, t_truth, f_truth, options, &m);
    if (!m.localised) continue;
    ++ev.localised;
    ev.segment_hits += m.segment_hit;
    ev.arc_errors.push_back(m.arc_error);
    if (m.set_scored) {
      ++ev.set_scored;
      ev.covered += m.covered;
      ev.set_widths.push_back(e.set_width);
      ev.flagged += m.flagged;
      if (m.one_segment) {
        ++ev.one_segment;
        ev.one_segment_hits += e.set_segment == contacts[ci].segment;
      }
    }
    if (!m.force_scored) continue;
    ev.force_ratios.push_back(m.force_ratio);
    ev.direction_cosines.push_back(m.direction_cosine);
    ev.unflagged_over_3x += !m.flagged && m.force_ratio > 3.0;
  }
  // False: overlaps no [t_on - tol, t_off + tol]; extra: overlaps one but matched none.
  for (int ei = 0; ei < ev.events; ++ei) {
    const ScoredEvent& e = events[ei];
    const bool overlaps = std::any_of(contacts.begin(), contacts.end(), [&](const TrueContact& c) {
      return e.t_start <= c.t_off + tol && e.t_end >= c.t_on - tol;
    });
    ev.event_false[ei] = !overlaps;
    ev.false_events += !overlaps;
    ev.extra_events += overlaps && ev.event_contact[ei] < 0;
  }
  if (t_truth.size() > 0) ev.observed_minutes = (t_truth[t_truth.size() - 1] - t_truth[0]) / 60.0;
  ScoreFreeTime(contacts, events, t_truth, &ev);
  UpdateRates(&ev);
  return ev;
}

std::vector<TrueContact> ContactsFromTruth(const Model& model, const Eigen::VectorXd& t,
                                           const Eigen::MatrixXd& q, const Eigen::MatrixXd& f,
                                           const Eigen::MatrixXd& p, double threshold,
                                           double merge_gap) {
  const Eigen::Index N = t.size();
  CHECK(q.rows() == N && q.cols() == model.nq()) << "q: expected " << N << "x" << model.nq();
  CHECK(f.rows() == N && f.cols() == 3 && p.rows() == N && p.cols() == 3) << "f, p: expected " << N << "x3";
  std::vector<std::pair<Eigen::Index, Eigen::Index>> runs;
  for (Eigen::Index k = 0; k < N; ++k) {
    if (!(f.row(k).norm() > threshold)) continue;
    if (!runs.empty() && t[k] - t[runs.back().second] <= merge_gap) {
      runs.back().second = k;
    } else {
      runs.push_back({k, k});
    }
  }
  std::vector<TrueContact> contacts;
  Kinematics kin;
  for (const auto& [a, b] : runs) {
    TrueContact c;
    c.kind = "log";
    c.t_on = t[a];
    c.t_off = t[b];
    const Eigen::Index m0 = a + (b - a) / 4, m1 = std::max(m0, b - (b - a) / 4);
    c.force = f.middleRows(m0, m1 - m0 + 1).colwise().mean().transpose();
    Eigen::Index largest = a;
    for (Eigen::Index k = a; k <= b; ++k) {
      if (f.row(k).norm() > f.row(largest).norm()) largest = k;
    }
    const Eigen::VectorXd qk = q.row(largest).transpose();
    const Eigen::Vector3d pk = p.row(largest).transpose();
    CalcKinematics(model, qk, &kin);
    double best = std::numeric_limits<double>::infinity();
    for (int seg = 0; seg < model.num_segments(); ++seg) {
      for (int j = 0; j <= 100; ++j) {
        const double d = (CalcBodyPoint(model, qk, kin, seg, j / 100.0) - pk).norm();
        if (d < best) {
          best = d;
          c.segment = seg + 1;
          c.s = j / 100.0;
        }
      }
    }
    contacts.push_back(c);
  }
  return contacts;
}

std::vector<std::string> ContactScoreColumns() {
  return {"contact",   "kind",      "t_on",          "t_off",        "segment",
          "s",         "f_true_norm", "status",      "event",        "delay",
          "duration_error", "localised", "segment_right", "arc_error", "force_scored",
          "force_ratio", "direction_cosine"};
}

const char* MatchStatusName(MatchStatus status) {
  switch (status) {
    case MatchStatus::kDetected: return "detected";
    case MatchStatus::kMasked: return "masked";
    case MatchStatus::kMissed: return "missed";
  }
  return "";
}

Eigen::MatrixXd ContactScoreTable(const std::vector<TrueContact>& contacts,
                                  const std::vector<ScoredEvent>& events,
                                  const Evaluation& evaluation) {
  CHECK_EQ(evaluation.matches.size(), contacts.size()) << "an evaluation of other contacts";
  Eigen::MatrixXd t(contacts.size(), ContactScoreColumns().size());
  for (size_t i = 0; i < contacts.size(); ++i) {
    const TrueContact& c = contacts[i];
    const EventMatch& m = evaluation.matches[i];
    const int e = m.status == MatchStatus::kDetected ? m.event
                  : m.status == MatchStatus::kMasked ? m.masked_by
                                                     : -1;
    CHECK_LT(e, static_cast<int>(events.size())) << "an evaluation of other events";
    t.row(i) << double(i + 1), ContactKindCode(c.kind), c.t_on, c.t_off, c.segment, c.s,
        c.force.norm(), static_cast<int>(m.status), e >= 0 ? events[e].event : 0, m.delay,
        m.duration_error, m.localised, m.segment_hit, m.arc_error, m.force_scored, m.force_ratio,
        m.direction_cosine;
  }
  return t;
}

void Accumulate(const Evaluation& part, Evaluation* total) {
  total->contacts += part.contacts;
  total->detected += part.detected;
  total->masked += part.masked;
  total->events += part.events;
  total->false_events += part.false_events;
  total->extra_events += part.extra_events;
  total->observed_minutes += part.observed_minutes;
  total->localised += part.localised;
  total->segment_hits += part.segment_hits;
  total->ambiguous += part.ambiguous;
  total->set_scored += part.set_scored;
  total->covered += part.covered;
  total->one_segment += part.one_segment;
  total->one_segment_hits += part.one_segment_hits;
  total->flagged += part.flagged;
  total->unflagged_over_3x += part.unflagged_over_3x;
  total->free_seconds += part.free_seconds;
  total->free_seconds_in_events += part.free_seconds_in_events;
  Append(part.set_widths, &total->set_widths);
  Append(part.delays, &total->delays);
  Append(part.duration_errors, &total->duration_errors);
  Append(part.arc_errors, &total->arc_errors);
  Append(part.force_ratios, &total->force_ratios);
  Append(part.direction_cosines, &total->direction_cosines);
  Append(part.matches, &total->matches);
  Append(part.event_contact, &total->event_contact);
  Append(part.event_false, &total->event_false);
  UpdateRates(total);
}

std::vector<bool> WindowMask(const Eigen::VectorXd& t, const TimeWindows& windows) {
  for (const auto& [t0, t1] : windows) CHECK_LE(t0, t1) << "window [t0, t1)";
  std::vector<bool> mask(t.size(), false);
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    for (const auto& [t0, t1] : windows) {
      if (t0 <= t[k] && t[k] < t1) {
        mask[k] = true;
        break;
      }
    }
  }
  return mask;
}

SampleStats EvaluateContactFreeMasked(const CsvTable& estimate, const std::vector<bool>& mask,
                                      const std::string& force_prefix) {
  CHECK_EQ(static_cast<int>(mask.size()), estimate.rows()) << "mask size";
  const std::string f = force_prefix + "f_hat";
  RequireColumns(estimate, {"t", "tau_hat0", "statistic", "above_on", f + "0", f + "1", f + "2"});
  SampleStats st;
  st.nq = estimate.CountColumns("tau_hat");
  const Eigen::VectorXd d2 = estimate.Column("statistic");
  const Eigen::VectorXd above = estimate.Column("above_on");
  const Eigen::MatrixXd f_hat = estimate.Columns(f).leftCols(3);
  double sum_d2 = 0.0, sum_f = 0.0;
  for (int k = 0; k < estimate.rows(); ++k) {
    if (!mask[k]) continue;
    ++st.samples;
    st.above_on += above[k] != 0.0;
    sum_d2 += d2[k];
    sum_f += f_hat.row(k).norm();
  }
  if (st.samples == 0) return st;
  st.false_alarm_rate = double(st.above_on) / st.samples;
  st.nees = sum_d2 / st.samples;
  st.nees_per_dof = st.nees / st.nq;
  st.mean_force_error = sum_f / st.samples;
  return st;
}

SampleStats EvaluateContactFree(const CsvTable& estimate, const TimeWindows& windows,
                                const std::string& force_prefix) {
  RequireColumns(estimate, {"t"});
  return EvaluateContactFreeMasked(estimate, WindowMask(estimate.Column("t"), windows),
                                   force_prefix);
}

double Median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  const size_t n = values.size();
  std::nth_element(values.begin(), values.begin() + n / 2, values.end());
  const double upper = values[n / 2];
  if (n % 2) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + n / 2);
  return 0.5 * (lower + upper);
}

std::vector<ScoredEvent> EventsFromTable(const CsvTable& table) {
  RequireColumns(table, {"event", "t_start", "t_detect", "t_end", "t_peak", "peak_statistic",
                         "peak_tau_norm", "max_tau_norm"});
  const bool localised = table.ColumnIndex("segment") >= 0;
  if (localised) {
    RequireColumns(table,
                   {"s", "p0", "p1", "p2", "f0", "f1", "f2", "chi2", "residual", "ambiguous"});
  }
  auto cell = [&](int r, const char* c) { return table.data(r, table.ColumnIndex(c)); };
  std::vector<ScoredEvent> events(table.rows());
  for (int r = 0; r < table.rows(); ++r) {
    ScoredEvent& e = events[r];
    e.event = PositiveInt(table, r, "event");
    e.t_start = cell(r, "t_start");
    e.t_detect = cell(r, "t_detect");
    e.t_end = cell(r, "t_end");
    e.t_peak = cell(r, "t_peak");
    e.peak_statistic = cell(r, "peak_statistic");
    e.peak_tau_norm = cell(r, "peak_tau_norm");
    e.max_tau_norm = cell(r, "max_tau_norm");
    const int line = table.lines[r];
    if (e.t_detect < e.t_start) throw InputError(table.path, line, "t_detect", "before t_start");
    if (e.t_end < e.t_start) throw InputError(table.path, line, "t_end", "before t_start");
    if (e.t_peak < e.t_start || e.t_peak > e.t_end) {
      throw InputError(table.path, line, "t_peak", "outside [t_start, t_end]");
    }
    if (localised) ReadLocalisation(table, r, &e);
  }
  return events;
}

std::vector<ScoredEvent> ReadEvents(const std::string& path) {
  return EventsFromTable(ReadCsv(path, 0));
}

void ReadCredibleSets(const std::string& path, std::vector<ScoredEvent>* events) {
  const CsvTable table = ReadCsv(path, 0);
  RequireColumns(table, {"event", "arc_lo", "arc_hi", "in_set"});
  std::vector<std::vector<std::pair<double, double>>> sets(events->size());
  for (int r = 0; r < table.rows(); ++r) {
    const int id = PositiveInt(table, r, "event");
    auto it = std::find_if(events->begin(), events->end(), [&](const ScoredEvent& e) { return e.event == id; });
    if (it == events->end()) {
      throw InputError(table.path, table.lines[r], "event", "no event " + std::to_string(id) + " in events.csv");
    }
    if (table.data(r, table.ColumnIndex("in_set")) != 1.0) continue;
    auto& set = sets[it - events->begin()];
    const double lo = table.data(r, table.ColumnIndex("arc_lo")), hi = table.data(r, table.ColumnIndex("arc_hi"));
    if (!set.empty() && std::abs(set.back().second - lo) < 1e-9) {
      set.back().second = hi;
    } else {
      set.push_back({lo, hi});
    }
  }
  for (size_t i = 0; i < events->size(); ++i) {
    if ((*events)[i].has_inference && !sets[i].empty()) (*events)[i].credible = sets[i];
  }
}

std::vector<TrueContact> ContactsFromTable(const CsvTable& table) {
  RequireColumns(table, {"contact", "kind", "t_on", "t_off", "segment", "s", "f0", "f1", "f2"});
  std::vector<TrueContact> contacts(table.rows());
  for (int r = 0; r < table.rows(); ++r) {
    TrueContact& c = contacts[r];
    const int line = table.lines[r];
    if (PositiveInt(table, r, "contact") != r + 1) {
      throw InputError(table.path, line, "contact",
                       "expected " + std::to_string(r + 1) + " (the row's 1-based position)");
    }
    const double kind = table.data(r, table.ColumnIndex("kind"));
    c.kind = kind == std::floor(kind) && std::abs(kind) < 10 ? ContactKindName(int(kind)) : "";
    if (c.kind.empty()) {
      throw InputError(table.path, line, "kind",
                       "expected 0 (push), 1 (pole) or 2 (table), got " + std::to_string(kind));
    }
    c.t_on = table.data(r, table.ColumnIndex("t_on"));
    c.t_off = table.data(r, table.ColumnIndex("t_off"));
    if (c.t_off < c.t_on) throw InputError(table.path, line, "t_off", "before t_on");
    c.segment = PositiveInt(table, r, "segment");
    c.s = Fraction(table, r, "s");
    c.force = Row3(table, r, "f");
  }
  return contacts;
}

std::vector<TrueContact> ReadContacts(const std::string& path) {
  return ContactsFromTable(ReadCsv(path, 0));
}

void WriteContacts(const std::string& path, const std::vector<TrueContact>& contacts) {
  const std::vector<std::string> cols = {"contact", "kind", "t_on", "t_off", "segment",
                                         "s",       "f0",   "f1",   "f2"};
  Eigen::MatrixXd data(contacts.size(), cols.size());
  for (size_t i = 0; i < contacts.size(); ++i) {
    const TrueContact& c = contacts[i];
    const int kind = ContactKindCode(c.kind);
    CHECK_GE(kind, 0) << "unknown contact kind '" << c.kind << "'";
    data.row(i) << double(i + 1), kind, c.t_on, c.t_off, c.segment, c.s, c.force.x(), c.force.y(),
        c.force.z();
  }
  WriteCsv(path, cols, data);
}

}  // namespace softdob
