#include "estimation/internal/estimate_plots.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "estimation/estimator_io.h"  // EventTableColumns
#include "problems/internal/gnuplot.h"

namespace softdob {
namespace {

constexpr const char* kEventColour = "#ffd9a0";
constexpr const char* kContactColour = "#3060c0";
constexpr int kMaxEventRows = 8;

double Quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::floor(p * (v.size() - 1)))];
}

// 1-based column of `name` in columns, 0 when absent.
int ColumnNumber(const std::vector<std::string>& columns, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? 0 : static_cast<int>(it - columns.begin()) + 1;
}

std::string Quoted(const std::string& s) { return "'" + s + "'"; }
// A gnuplot double-quoted title: a newline in s breaks the line.
std::string Title(const std::string& s) {
  std::string t = "\"";
  for (char c : s) t += c == '\n' ? std::string("\\n") : std::string(1, c);
  return t + "\"";
}

// Events shaded from declaration to end; true contacts a band at the bottom (objects are
// global: every panel of the multiplot shows them).
void Bands(const EstimatePlotInput& in, std::ostringstream& s) {
  int id = 1;
  for (const LocalisedEvent& le : *in.events) {
    const ContactEvent& e = le.event;
    s << "set object " << id++ << " rect from " << e.t_detect << ", graph 0 to " << e.t_end
      << ", graph 1 fc rgb '" << kEventColour << "' fs solid 0.6 noborder behind\n";
  }
  for (const TrueContact& c : in.contacts) {
    s << "set object " << id++ << " rect from " << c.t_on << ", graph 0 to " << c.t_off
      << ", graph 0.05 fc rgb '" << kContactColour << "' fs solid 0.8 noborder front\n";
  }
}

// The legend entries of the bands (as the last items of a plot command).
std::string BandKeys(const EstimatePlotInput& in) {
  std::string k;
  if (!in.events->empty()) {
    k += ", keyentry with boxes fs solid 0.6 fc rgb '" + std::string(kEventColour) +
         "' title 'detected event (declared to end)'";
  }
  if (!in.contacts.empty()) {
    k += ", keyentry with boxes fs solid 0.8 fc rgb '" + std::string(kContactColour) +
         "' title 'true contact (contacts.csv)'";
  }
  return k;
}

// One line per 1-based column of `file` in cols, titled titles[a] (colour a + 1).
void Series(std::ostringstream& s, const std::string& file, const std::vector<int>& cols,
            const std::string& style, const std::vector<std::string>& titles, bool first) {
  for (size_t a = 0; a < cols.size(); ++a) {
    s << (first && a == 0 ? "" : ", ") << Quoted(file) << " using 1:" << cols[a]
      << " with lines lw 2" << style << " lc " << a + 1 << " title " << Quoted(titles[a]);
  }
}

std::vector<int> Named(const std::vector<std::string>& columns, const std::string& prefix, int n) {
  std::vector<int> c;
  for (int a = 0; a < n; ++a) {
    if (const int k = ColumnNumber(columns, prefix + std::to_string(a)); k > 0) c.push_back(k);
  }
  return c;
}

std::vector<std::string> Titles(const std::string& stem, int n, const std::string& suffix) {
  std::vector<std::string> t;
  for (int a = 0; a < n; ++a) {
    t.push_back(stem + (stem == "f_" ? std::string(1, "xyz"[a]) : std::to_string(a)) + suffix);
  }
  return t;
}

// The true force f_ext (dashed) and its samples beyond the axis limit (clipped, marked).
void TruthForce(const EstimatePlotInput& in, double limit, std::ostringstream& s) {
  const std::vector<int> f = Named(in.log->columns, "f_ext", 3);
  if (f.size() != 3) return;
  Series(s, in.log_path, f, " dt 2", Titles("f_", 3, " true, at its own point"), false);
  if (limit <= 0) return;
  for (int a = 0; a < 3; ++a) {
    s << ", " << Quoted(in.log_path) << " using 1:(abs(column(" << f[a] << ")) > " << limit
      << " ? sgn(column(" << f[a] << ")) * " << limit * 0.98 << " : NaN) with points pt 9 ps 1.2 "
      << "lc rgb 'red' " << (a == 0 ? "title 'true force beyond the axis (clipped)'" : "notitle");
  }
}

std::vector<double> Magnitudes(const Eigen::MatrixXd& m, int col0, int n, bool nonzero) {
  std::vector<double> v;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (int c = col0; c < col0 + n; ++c) {
      if (!nonzero || m(r, c) != 0.0) v.push_back(std::abs(m(r, c)));
    }
  }
  return v;
}

std::string Range(double limit) {
  std::ostringstream s;
  if (limit > 0) s << "set yrange [" << -limit << ":" << limit << "]\n";
  return s.str();
}

std::vector<double> TruthMagnitudes(const EstimatePlotInput& in) {
  const int f = in.log->ColumnIndex("f_ext0");
  return f >= 0 && in.log->CountColumns("f_ext") >= 3 ? Magnitudes(in.log->data, f, 3, true)
                                                      : std::vector<double>();
}

// The force at the --point body point(s): components for one point, norms for several.
void PointForcePanel(const EstimatePlotInput& in, std::ostringstream& s) {
  const std::vector<std::string>& cols = *in.estimate_columns;
  const bool truth = in.log->CountColumns("f_ext") >= 3;
  std::ostringstream title;
  if (in.points.size() == 1) {
    const std::vector<int> f = Named(cols, in.prefixes[0] + "f_hat", 3);
    const double limit = RobustForceLimit(Magnitudes(*in.estimate, f[0] - 1, 3, false), TruthMagnitudes(in));
    title << "f_hat at body point " << in.points[0].segment + 1 << ":" << in.points[0].s
          << " (--point, solid)"
          << (truth ? "\ntrue contact force at its own point (dashed)" : "\nno true force in the log");
    s << "set title " << Title(title.str()) << "\nset ylabel 'f [N]'\n" << Range(limit) << "plot ";
    Series(s, (in.out / "estimate.csv").string(), f, "", Titles("f_", 3, " estimated"), true);
    if (truth) TruthForce(in, limit, s);
  } else {
    title << "||f_hat|| at each body point" << (truth ? "; ||f_ext|| true, at its own point (black)" : "");
    // The robust axis on the norms (components of every point; the truth's nonzero norms).
    std::vector<double> est_norms, truth_norms;
    for (size_t b = 0; b < in.points.size(); ++b) {
      const int c0 = Named(cols, in.prefixes[b] + "f_hat", 3)[0] - 1;
      for (Eigen::Index r = 0; r < in.estimate->rows(); ++r) {
        est_norms.push_back(in.estimate->block(r, c0, 1, 3).norm());
      }
    }
    if (truth) {
      const Eigen::MatrixXd f = in.log->Columns("f_ext");
      for (Eigen::Index r = 0; r < f.rows(); ++r) {
        if (f.row(r).norm() > 0) truth_norms.push_back(f.row(r).norm());
      }
    }
    const double limit = RobustForceLimit(est_norms, truth_norms);
    s << "set title " << Quoted(title.str()) << "\nset ylabel '|f| [N]'\n";
    if (limit > 0) s << "set yrange [0:" << limit << "]\n";
    s << "plot ";
    for (size_t b = 0; b < in.points.size(); ++b) {
      const std::vector<int> f = Named(cols, in.prefixes[b] + "f_hat", 3);
      std::ostringstream name;
      name << "point " << in.points[b].segment + 1 << ":" << in.points[b].s;
      s << (b ? ", " : "") << Quoted((in.out / "estimate.csv").string()) << " using 1:(sqrt(column("
        << f[0] << ")**2 + column(" << f[1] << ")**2 + column(" << f[2] << ")**2)) with lines lw 2 lc "
        << b + 1 << " title " << Quoted(name.str());
    }
    if (truth) {
      const std::vector<int> f = Named(in.log->columns, "f_ext", 3);
      s << ", " << Quoted(in.log_path) << " using 1:(sqrt(column(" << f[0] << ")**2 + column(" << f[1]
        << ")**2 + column(" << f[2] << ")**2)) with lines lw 1 lc rgb 'black' title '||f_ext|| true'";
    }
  }
  s << BandKeys(in) << "\nset yrange [*:*]\n";
}

// The force at each event's localised point (localised_force.csv), one line per event.
void LocalisedForcePanel(const EstimatePlotInput& in, std::ostringstream& s) {
  const Eigen::MatrixXd& lf = *in.localised_force;
  const double limit = RobustForceLimit(Magnitudes(lf, 4, 3, false), TruthMagnitudes(in));
  const bool truth = in.log->CountColumns("f_ext") >= 3;
  s << "set title " << Title(std::string("f_hat at each event's localised point (solid)") +
                           (truth ? "\ntrue contact force at its own point (dashed)" : ""))
    << "\nset ylabel 'f [N]'\n"
    << Range(limit) << "plot ";
  const std::string file = (in.out / "localised_force.csv").string();
  bool first = true;
  for (Eigen::Index r0 = 0; r0 < lf.rows();) {
    Eigen::Index r1 = r0;
    while (r1 + 1 < lf.rows() && lf(r1 + 1, 1) == lf(r0, 1)) ++r1;
    for (int a = 0; a < 3; ++a) {
      s << (first && a == 0 ? "" : ", ") << Quoted(file) << " every ::" << r0 << "::" << r1
        << " using 1:" << 5 + a << " with lines lw 2 lc " << a + 1 << " "
        << (first ? "title 'f_" + std::string(1, "xyz"[a]) + " at the localised point'" : "notitle");
    }
    first = false;
    r0 = r1 + 1;
  }
  if (truth) TruthForce(in, limit, s);
  s << BandKeys(in) << "\nset yrange [*:*]\n";
}

void StatisticPanel(const EstimatePlotInput& in, std::ostringstream& s) {
  const int c = ColumnNumber(*in.estimate_columns, "statistic");
  s << "set title 'detection statistic d2 = tau_hat^T Sigma^-1 tau_hat (log scale) and the "
       "detector''s thresholds'\nset ylabel 'd2'\nset logscale y\nplot "
    << Quoted((in.out / "estimate.csv").string()) << " using 1:(column(" << c << ") > 1e-2 ? column("
    << c << ") : 1e-2) with lines lw 1.5 lc rgb '#404040' title 'd2', " << in.on_threshold
    << " with lines dt 2 lw 2 lc rgb 'red' title 'ON threshold', " << in.off_threshold
    << " with lines dt 3 lw 2 lc rgb 'blue' title 'OFF threshold'" << BandKeys(in)
    << "\nunset logscale y\n";
}

}  // namespace

std::vector<std::string> LocalisedForceColumns() {
  return {"t", "event", "segment", "s", "f0", "f1", "f2"};
}

Eigen::MatrixXd LocalisedForceTable(const Model& model, const CartesianMapOptions& map,
                                    const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
                                    const Eigen::MatrixXd& tau_hat,
                                    const std::vector<LocalisedEvent>& events) {
  CHECK(q.rows() == t.size() && tau_hat.rows() == t.size()) << "rows of t, q, tau_hat";
  CartesianForceMapper mapper(model, map);
  std::vector<Eigen::Matrix<double, 1, 7>> rows;
  for (size_t i = 0; i < events.size(); ++i) {
    if (!events[i].localised || events[i].localisation.best.segment < 0) continue;
    const ContactEvent& e = events[i].event;
    const ContactCandidate& b = events[i].localisation.best;
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      if (t[k] < e.t_start || t[k] > e.t_end) continue;
      const Eigen::Vector3d f =
          mapper.Map(q.row(k).transpose(), tau_hat.row(k).transpose(), b.segment, b.s).force;
      Eigen::Matrix<double, 1, 7> r;
      r << t[k], double(i + 1), double(b.segment + 1), b.s, f.transpose();
      rows.push_back(r);
    }
  }
  Eigen::MatrixXd table(rows.size(), 7);
  for (size_t r = 0; r < rows.size(); ++r) table.row(r) = rows[r];
  return table;
}

double RobustForceLimit(const std::vector<double>& estimate, const std::vector<double>& truth) {
  return 1.2 * std::max(Quantile(estimate, 0.995), Quantile(truth, 0.95));
}

std::string EstimatePlotScript(const EstimatePlotInput& in) {
  const bool localised = in.localised_force && in.localised_force->rows() > 0;
  const int panels = 3 + (localised ? 1 : 0) + (in.detection ? 1 : 0);
  const std::string est = (in.out / "estimate.csv").string();
  std::ostringstream s;
  s << std::setprecision(10) << GnuplotHeader((in.out / "estimate.png").string(), 1100, 340 * panels)
    << "set multiplot layout " << panels << ",1\nset xlabel 't [s]'\n"
    << "set key outside right top font ',9' spacing 0.85\n"
    << "set lmargin 10\nset rmargin 40\nset termoption noenhanced\n";
  Bands(in, s);
  s << "set title 'configuration q from the log'\nset ylabel 'q [m]'\nplot ";
  Series(s, in.log_path, Named(in.log->columns, "q", in.nq), "", Titles("q", in.nq, ""), true);
  s << BandKeys(in) << "\n";
  const std::vector<int> tau_ext = Named(in.log->columns, "tau_ext", in.nq);
  s << "set title 'estimated tau_hat (solid)"
    << (tau_ext.empty() ? "; no true tau_ext in the log" : " against the true tau_ext (dashed)")
    << "'\nset ylabel 'tau [N]'\nplot ";
  Series(s, est, Named(*in.estimate_columns, "tau_hat", in.nq), "", Titles("tau_hat", in.nq, ""), true);
  if (!tau_ext.empty()) Series(s, in.log_path, tau_ext, " dt 2", Titles("tau_ext", in.nq, " true"), false);
  s << BandKeys(in) << "\n";
  PointForcePanel(in, s);
  if (localised) LocalisedForcePanel(in, s);
  if (in.detection) StatisticPanel(in, s);
  s << "unset multiplot\n";
  return s.str();
}

std::string EventsPlotScript(const EstimatePlotInput& in) {
  const int n = std::min<int>(in.events->size(), kMaxEventRows);
  if (n == 0) return "";
  const std::string est = (in.out / "estimate.csv").string();
  const int stat = ColumnNumber(*in.estimate_columns, "statistic");
  std::ostringstream s;
  s << std::setprecision(10) << GnuplotHeader((in.out / "events.png").string(), 1100, 340 * n)
    << "set multiplot layout " << n << ",1\nset xlabel 't [s]'\n"
    << "set key outside right top font ',9' spacing 0.85\n"
    << "set lmargin 10\nset rmargin 44\nset termoption noenhanced\nset ylabel 'tau_hat [N]'\n"
    << "set y2label 'd2 (log)' offset -2,0\nset logscale y2\nset y2tics\n";
  Bands(in, s);
  for (int i = 0; i < n; ++i) {
    const LocalisedEvent& le = (*in.events)[i];
    const ContactEvent& e = le.event;
    const double pad = std::max(1.0, 0.25 * (e.t_end - e.t_start));
    std::ostringstream title;
    title << std::setprecision(4) << "event " << i + 1
          << (i == 0 && in.events->size() > static_cast<size_t>(n)
                  ? " (the first " + std::to_string(n) + " of " + std::to_string(in.events->size()) + ")"
                  : "")
          << ": above ON from " << e.t_start
          << " s, declared " << e.t_detect << " s, end " << e.t_end << " s";
    if (le.localised && le.localisation.best.segment >= 0) {
      const ContactCandidate& b = le.localisation.best;
      title << "\nlocalised on segment " << b.segment + 1 << " at s = " << b.s << ", |f| = "
            << b.force.norm() << " N, chi2 " << b.chi2 << (le.localisation.ambiguous ? " (ambiguous)" : "");
    }
    s << "set xrange [" << e.t_start - pad << ":" << e.t_end + pad << "]\nset title "
      << Title(title.str()) << "\nplot ";
    Series(s, est, Named(*in.estimate_columns, "tau_hat", in.nq), "", Titles("tau_hat", in.nq, ""), true);
    s << ", " << Quoted(est) << " using 1:(column(" << stat << ") > 1e-2 ? column(" << stat
      << ") : 1e-2) axes x1y2 with lines lw 1.5 lc rgb '#404040' title 'd2 (right axis)', "
      << in.on_threshold << " axes x1y2 with lines dt 2 lw 2 lc rgb 'red' title 'ON threshold (right)'"
      << BandKeys(in) << "\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

std::string SensitivityPlotScript(const std::filesystem::path& out, double t_first, double t_last,
                                  double within, double probability, bool events) {
  const std::string csv = "'" + (out / "sensitivity.csv").string() + "'";
  std::ostringstream s;
  s << std::setprecision(10) << GnuplotHeader((out / "sensitivity.png").string(), 1000, 500)
    << "set termoption noenhanced\nset datafile separator ','\nset grid\nset logscale y\n"
    << "set xlabel 'arc position along the body (segment - 1 + s)'\n"
    << "set ylabel 'smallest force detected [N]'\nset key top left\n"
    << "set title 'smallest normal force the change test detects with probability " << probability
    << " within " << within << " s, at rest (its onset threshold)'\n"
    << "plot " << csv << " every ::1 using ($1 == " << t_first << " ? $2 - 1 + $3 : 1/0):4 with lines lw 2 "
    << "lc rgb '#1f77b4' title 'best direction, t = " << t_first << " s', "
    << csv << " every ::1 using ($1 == " << t_first << " ? $2 - 1 + $3 : 1/0):5 with lines lw 2 dt 2 "
    << "lc rgb '#1f77b4' title 'worst direction, t = " << t_first << " s', "
    << csv << " every ::1 using ($1 == " << t_last << " ? $2 - 1 + $3 : 1/0):4 with lines lw 2 "
    << "lc rgb '#d62728' title 'best direction, t = " << t_last << " s', "
    << csv << " every ::1 using ($1 == " << t_last << " ? $2 - 1 + $3 : 1/0):5 with lines lw 2 dt 2 "
    << "lc rgb '#d62728' title 'worst direction, t = " << t_last << " s'";
  if (events) {
    const std::vector<std::string> cols = EventTableColumns(true);
    auto col = [&](const char* name) { return std::find(cols.begin(), cols.end(), name) - cols.begin() + 1; };
    s << ", '" << (out / "events.csv").string() << "' every ::1 using ($" << col("segment") << " - 1 + $"
      << col("s") << "):" << col("f_norm") << " with points pt 7 ps 1.2 lc rgb 'black' title 'events: localised |f|'";
  }
  s << "\n";
  return s.str();
}

}  // namespace softdob
