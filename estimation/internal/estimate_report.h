#ifndef SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_REPORT_H_
#define SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_REPORT_H_

// softdob_estimate's report: the parts of summary.json, from an Estimator run over a log
// (the plots: estimate_plots.h).

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "estimation/estimator.h"
#include "estimation/estimator_io.h"
#include "estimation/evaluation.h"
#include "problems/motion_log.h"

namespace softdob {

// What summary.json names of the run (the tool's flags).
struct EstimateRunInfo {
  std::string model_file, log_file, observer, gains_file, gp_file, gp_input, hold,
      covariance_file;
  double gamma0 = 0.0, pole = 0.0, weight = 0.0;
};

// summary.json without wall_seconds and the calibration block: the run, the final estimate
// (and force at a single body point), the detection block with every event, and errors
// against the log's ground truth when it has tau_ext (f_ext for the force). `table` is
// estimate.csv's data in `layout`, tau_hat its rows x nq estimate, above_on the samples
// above the detector's ON threshold.
nlohmann::json EstimateSummaryJson(const EstimateRunInfo& info, const Estimator& est,
                                   const MotionLog& log, const EstimateCsvLayout& layout,
                                   const Eigen::MatrixXd& table, const Eigen::MatrixXd& tau_hat,
                                   int64_t above_on);

// summary.json's "contacts" block (issue 22): the true contacts of `file` scored against the
// run's events by the evaluation protocol (evaluation.h): the counts and rates, the median
// delay, and per contact its row of ContactScoreTable by name.
nlohmann::json ContactsJson(const std::string& file, const std::vector<TrueContact>& contacts,
                            const std::vector<ScoredEvent>& events, const Evaluation& e,
                            const EvaluationOptions& options);
// The run's events as the protocol reads them back from events.csv (EventsFromTable on
// EventTable's columns): one conversion for the CLI and the evaluation.
std::vector<ScoredEvent> ScoredEventsOf(const std::vector<LocalisedEvent>& events, bool localised);

// summary.json's "calibration" block: the calibration log and the sizes of its terms.
nlohmann::json CalibrationJson(const CovarianceCalibration& c, const std::string& log);

// summary.json's "detection" block: the covariance model, the detector's settings and
// thresholds, the fraction of samples above ON and every event (with its localisation).
nlohmann::json DetectionJson(const Estimator& est, const std::string& covariance_file,
                             double fraction_above_on);

// Errors against the log's ground truth tau_ext (rows x nq) and, with one body point and
// f_ext, the final force error.
nlohmann::json TruthErrorsJson(const Eigen::VectorXd& t, const Eigen::MatrixXd& tau_hat,
                               const Eigen::MatrixXd& tau_ext, const Eigen::Vector3d* f_final,
                               const Eigen::Vector3d* f_ext_final);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_INTERNAL_ESTIMATE_REPORT_H_
