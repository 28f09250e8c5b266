#ifndef SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_PLOTS_H_
#define SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_PLOTS_H_

// softdob_estimate's plots (issue 22): the gnuplot scripts of OUT/estimate.png and
// OUT/events.png, and OUT/localised_force.csv, the force at each event's localised point.
//  - estimate.png: q; tau_hat (solid) against the log's tau_ext (dashed, found by column
//    name); the force: at each event's localised point (localised_force.csv) beside the
//    true contact force f_ext at its own point, or at the body point(s) of --point when
//    nothing was localised; with detection, the statistic d2 (log scale) with the ON and
//    OFF thresholds. The force axis is robust: the 99.5 % quantile of the estimates and the
//    95 % quantile of the true force's nonzero samples, so impact spikes (18 N on the
//    demo's pole run against 0.3-8 N of contact) are clipped and marked at the edge.
//    Events are shaded from declaration to end, true contacts (contacts.csv) a band at
//    the bottom of every panel; every line and band has a legend entry.
//  - events.png: one row per event (the first 8): tau_hat and d2 with the ON threshold
//    around it, titled with its times and localisation.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "estimation/cartesian_force.h"
#include "estimation/estimator.h"
#include "estimation/evaluation.h"
#include "problems/csv_table.h"

namespace softdob {

// localised_force.csv: per localised event, its samples t in [t_start, t_end]: t [s],
// event (1-based), segment (1-based), s, f0..2 [N] = pinv(Jc(q; segment, s)^T) tau_hat
// (the map of --pinv). t (N), q (N x nq), tau_hat (N x nq).
std::vector<std::string> LocalisedForceColumns();
Eigen::MatrixXd LocalisedForceTable(const Model& model, const CartesianMapOptions& map,
                                    const Eigen::VectorXd& t, const Eigen::MatrixXd& q,
                                    const Eigen::MatrixXd& tau_hat,
                                    const std::vector<LocalisedEvent>& events);

struct EstimatePlotInput {
  std::filesystem::path out;
  std::string log_path;  // absolute
  const CsvTable* log = nullptr;               // the log (truth columns by name)
  const Eigen::MatrixXd* estimate = nullptr;   // estimate.csv's data
  const std::vector<std::string>* estimate_columns = nullptr;
  const Eigen::MatrixXd* localised_force = nullptr;  // LocalisedForceTable, or null/empty
  const std::vector<LocalisedEvent>* events = nullptr;
  std::vector<TrueContact> contacts;  // empty: no band
  std::vector<BodyPoint> points;      // the estimator's (resolved)
  std::vector<std::string> prefixes;  // their column prefixes
  int nq = 0;
  bool detection = false;
  double on_threshold = 0.0, off_threshold = 0.0;
};

// The robust limit of a force axis [N]: 1.2 max(the 99.5 % quantile of |estimate|, the
// 95 % quantile of the nonzero |truth| samples); 0 when both are empty or zero.
double RobustForceLimit(const std::vector<double>& estimate, const std::vector<double>& truth);

std::string EstimatePlotScript(const EstimatePlotInput& in);
// "" when there are no events.
std::string EventsPlotScript(const EstimatePlotInput& in);

// OUT/sensitivity.png from OUT/sensitivity.csv (sensitivity.h's table, `times` distinct
// times): the smallest detectable force along the body (arc position segment - 1 + s), best
// and worst normal direction, at the first and the last time of the table; with
// `events`, OUT/events.csv's localised events on it (their arc position and |f|): an
// event below the curve was felt by luck, a contact above it missed is a miss the map
// did not predict.
std::string SensitivityPlotScript(const std::filesystem::path& out, double t_first, double t_last,
                                  double within, double probability, bool events);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_PLOTS_H_
