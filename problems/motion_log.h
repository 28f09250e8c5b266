#ifndef SOFTDOB_PROBLEMS_MOTION_LOG_H_
#define SOFTDOB_PROBLEMS_MOTION_LOG_H_

// The one reader of a robot's motion log, shared by identification, Algorithm 1 and the
// estimators. A log is a CSV table (csv_table.h) with columns
//     t [s], q0..q{nq-1} [m], u0..u{nu-1} [N m for paired torques, Pa for chambers]
// and any extra columns (ground truth tau_ext0.., f_ext0..2, p_ext0..2 of the simulators,
// q_clean0.. of the twins), which the reader keeps in `table` for callers that want them.

#include <Eigen/Core>
#include <string>

#include "problems/csv_table.h"

namespace softdob {

struct MotionLogOptions {
  int min_rows = 1;                       // fewer data rows: an error
  double max_gap = 0.0;                   // [s] largest step of t; 0: no limit
  std::string max_gap_flag = "--max_gap"; // the setting named in a gap's message
  std::string model_name;                 // named in column-count messages, when given
};

struct MotionLog {
  CsvTable table;          // the whole file (path, header, file lines of each row)
  Eigen::VectorXd t;       // rows [s], strictly increasing
  Eigen::MatrixXd q;       // rows x nq [m]
  Eigen::MatrixXd u;       // rows x nu (rows x 0 when nu = 0)
  int rows() const { return static_cast<int>(t.size()); }
  const std::string& path() const { return table.path; }
  // Whether the optional column block PREFIX0..PREFIX{expected-1} is present; throws
  // InputError (file, header line, "PREFIX0..") when some but not `expected` are.
  bool HasColumns(const std::string& prefix, int expected) const;
};

// Reads a log for a model with nq coordinates and nu inputs. Throws InputError (file,
// line, field) when the file is unreadable or malformed (csv_table.h), has no column t,
// t is not strictly increasing or (max_gap > 0) jumps by more than max_gap, the count of
// q or u columns is not nq / nu ("expected N columns, got M"), or it has fewer than
// min_rows rows. CHECKs nq >= 1, nu >= 0 (programmer errors).
MotionLog ReadMotionLog(const std::string& path, int nq, int nu,
                        const MotionLogOptions& options = {});

}  // namespace softdob

#endif  // SOFTDOB_PROBLEMS_MOTION_LOG_H_
