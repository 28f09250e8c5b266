#ifndef SOFTDOB_ESTIMATION_ESTIMATOR_IO_H_
#define SOFTDOB_ESTIMATION_ESTIMATOR_IO_H_

// Files of the online estimator (estimator.h), as softdob_estimate writes them:
//  - covariance.json: a TauCovarianceModel (estimate_covariance.h) in SI units,
//      {"gamma_per_s": gamma, "noise_intensity_N2s": W (nq x nq rows),
//       "model_error_N2": Sigma_model (nq x nq rows), "use_gp_variance": bool,
//       "gp_variance_scale": kappa}
//  - estimate.csv: one row per sample (EstimateCsvLayout below);
//  - events.csv: one row per contact event (EventTableColumns / EventTable).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "estimation/estimate_covariance.h"
#include "estimation/estimator.h"

namespace softdob {

// A body point written SEG:S, SEG the 1-based segment (base to tip), S in [0, 1] the fraction
// along it (e.g. "3:1", the tip of segment 3). Throws InputError naming `field` otherwise.
BodyPoint ParseBodyPoint(const std::string& text, int num_segments, const std::string& field);

// softdob_estimate's --point: "all" or "" (every segment tip: an empty list, the
// Estimator's default) or a comma-separated list of SEG:S ("1:1,2:0.5,3:1"). Throws
// InputError naming `field` and the bad entry.
std::vector<BodyPoint> ParseBodyPoints(const std::string& text, int num_segments,
                                       const std::string& field);

// The prefixes of estimate.csv's per-point columns: "tipB_" (B = 1..n) for the segment tips
// (tips: no point given, or --point=all), "" for one given point (the columns of issue 8,
// unchanged), "pointK_" (K = 1..m in the order given) for several given points.
std::vector<std::string> ForceColumnPrefixes(bool tips, int points);

// Reads covariance.json for a model with nq coordinates. Throws InputError (file, field)
// when it is unreadable, not JSON, lacks a field, has a matrix of the wrong size or a
// non-number, or the model is invalid (TauCovarianceModel::IsValid).
TauCovarianceModel ReadCovarianceFile(const std::string& path, int nq);
// The text of covariance.json (2-space indented JSON, full double precision).
std::string FormatCovarianceJson(const TauCovarianceModel& model);

// The columns of estimate.csv for an estimator:
//   t, tau_hat0.., then per body point B (prefix ForceColumnPrefixes: "tipB_" for the
//   per-segment tips, B = 1..n; no prefix for one given point; "pointK_" for the K-th of
//   several given points) f_hat0..2, f_residual, f_rank; qhat0..,
//   gamma, correction, status (UpdateStatus as an integer);
//   with a covariance model: tau_hat_var0.. (the diagonal of Sigma [N^2]), per body point
//   f_cov_xx, _xy, _xz, _yy, _yz, _zz [N^2], statistic, above_on, in_contact.
class EstimateCsvLayout {
 public:
  explicit EstimateCsvLayout(const Estimator& estimator);
  const std::vector<std::string>& columns() const { return columns_; }
  // 1-based index of the first f_hat column (for gnuplot).
  int first_force_column() const { return first_force_column_; }
  // Per body point (Estimator::points() order), the prefix of its columns.
  const std::vector<std::string>& prefixes() const { return prefixes_; }
  // Writes one sample into row (columns().size() entries).
  void Fill(const EstimatorOutput& out, double* row) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::string> prefixes_;
  int first_force_column_ = 0;
  int nq_ = 0;
  bool covariance_ = false;
  bool change_ = false;  // the change test's statistics (change_statistic, release_statistic)
};

// events.csv: event, t_start, t_detect, t_end, t_peak, peak_statistic, peak_tau_norm,
// max_tau_norm; with localisation also segment (1-based), s, p0..2 [m], f0..2 [N], f_norm,
// chi2, residual [N], ambiguous, runner_up_segment, runner_up_s, runner_up_chi2 (chi2 and
// the ambiguity under the localiser's covariance, --localise_covariance), then the same
// solution under the predicted covariance (LocalisedEvent::predicted, issue 22):
// chi2_predicted, dof (nq minus the fitted parameters s, f: nq - 4 in general;
// LocalisationScore), p_value
// (P(chi-square(dof) >= chi2_predicted)), ambiguous_predicted (the runner-up within
// ambiguity_chi2 of the best, both re-scored with the predicted covariance); then the
// contact load and the inference (docs/contact.md): t_plateau_from, t_plateau_to [s] (the
// settled window averaged), plateau_samples, has_baseline (0: no sample before the event,
// baseline 0), flags (AmbiguityFlag bits: 1 the credible set touches several segments, 2 it
// is wider than --localise_max_width, 4 the force varies across it by more than
// --localise_max_force_spread; 0 unambiguous), set_lo, set_hi (the set's hull, arc in
// segment lengths from the base), set_width (its total length), set_segment (1-based when
// the set lies in one segment, else 0), f_lo, f_hi [N] (|f| over the set), inflation (the
// model error's 1 + kappa^2 d2 / nq), p_value_inference (of the best point's chi2 / inflation,
// chi-square(nq - 3) for the normal force). The point, force, chi2 and residual above are
// the inference's best point; `ambiguous` is flags != 0.
std::vector<std::string> EventTableColumns(bool localised);
Eigen::MatrixXd EventTable(const std::vector<LocalisedEvent>& events, bool localised);

// posterior.csv: per localised event and grid cell, event, segment (1-based), s (the cell
// centre), arc_lo, arc_hi (the cell, segment lengths from the base), chi2 (untempered),
// cost (the inference's J), posterior (the cell's mass), f_norm [N], in_set (0/1).
std::vector<std::string> PosteriorTableColumns();
Eigen::MatrixXd PosteriorTable(const std::vector<LocalisedEvent>& events);

// localisation_history.csv: per event, its provisional (at detection), refined (while open)
// and final localisation: event, t [s] (when made), t_from, t_to [s] (the plateau averaged),
// segment (1-based), s, p0..2 [m], f0..2 [N], f_norm, set_width, flags, final (0/1).
std::vector<std::string> LocalisationHistoryColumns();
Eigen::MatrixXd LocalisationHistoryTable(const std::vector<LocalisedEvent>& events);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_ESTIMATOR_IO_H_
