#include "problems/motion_log.h"

#include <glog/logging.h>

#include "problems/errors.h"

namespace softdob {
namespace {

std::string CountMessage(const std::string& prefix, int expected, int got,
                         const std::string& model_name) {
  std::string s = prefix + " columns: expected " + std::to_string(expected);
  if (expected > 0) s += " (" + prefix + "0.." + prefix + std::to_string(expected - 1) + ")";
  s += " columns" + (model_name.empty() ? std::string() : " for model " + model_name) +
       ", got " + std::to_string(got);
  return s;
}

}  // namespace

bool MotionLog::HasColumns(const std::string& prefix, int expected) const {
  const int got = table.CountColumns(prefix);
  if (got > 0 && got != expected) {
    throw InputError(table.path, 1, prefix + "0..", CountMessage(prefix, expected, got, ""));
  }
  return got > 0;
}

MotionLog ReadMotionLog(const std::string& path, int nq, int nu,
                        const MotionLogOptions& options) {
  CHECK_GE(nq, 1);
  CHECK_GE(nu, 0);
  MotionLog log;
  log.table = ReadCsv(path, 1);
  const CsvTable& table = log.table;
  if (table.ColumnIndex("t") < 0) {
    throw InputError(path, 1, "t", "missing time column 't' (layout: t, q0.., u0..)");
  }
  if (!(options.max_gap >= 0)) {
    throw InputError("", 0, options.max_gap_flag, "must be >= 0 [s]");
  }
  CheckStrictlyIncreasing(table, "t", options.max_gap, options.max_gap_flag);
  for (const auto& [prefix, expected] : {std::pair<std::string, int>{"q", nq}, {"u", nu}}) {
    const int got = table.CountColumns(prefix);
    if (got != expected) {
      throw InputError(path, 1, prefix + "0..",
                       CountMessage(prefix, expected, got, options.model_name));
    }
  }
  if (table.rows() < options.min_rows) {
    throw InputError(path, 0, "",
                     "log too short: expected at least " + std::to_string(options.min_rows) +
                         " samples, got " + std::to_string(table.rows()));
  }
  log.t = table.Column("t");
  log.q = table.Columns("q");
  log.u = nu > 0 ? table.Columns("u") : Eigen::MatrixXd::Zero(table.rows(), 0);
  return log;
}

}  // namespace softdob
