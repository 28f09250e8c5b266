#include "identification/ident_log.h"

#include <glog/logging.h>

#include <cmath>
#include <sstream>

#include "problems/motion_log.h"
#include "problems/errors.h"

namespace softdob {

IdentLog ReadIdentLog(const std::string& path, int nq, int nu, int min_samples,
                      double max_gap) {
  MotionLogOptions options;
  options.min_rows = min_samples;
  options.max_gap = max_gap;
  MotionLog m = ReadMotionLog(path, nq, nu, options);
  IdentLog log;
  log.name = path;
  log.t = std::move(m.t);
  log.q = std::move(m.q);
  log.u = std::move(m.u);
  return log;
}

void CheckIdentLog(const IdentLog& log) {
  CHECK_EQ(log.q.rows(), log.t.size()) << log.name << ": q rows";
  CHECK_EQ(log.u.rows(), log.t.size()) << log.name << ": u rows";
}

std::string RestDetectorOptions::Validate() const {
  if (!(q_threshold > 0)) return "rest q_threshold must be > 0 [m]";
  if (!(dwell >= 0)) return "rest dwell must be >= 0 [s]";
  if (!(u_tolerance >= 0)) return "rest u_tolerance must be >= 0";
  if (!(discard_fraction >= 0 && discard_fraction < 1)) {
    return "rest discard_fraction must be in [0, 1)";
  }
  return "";
}

std::vector<RestPhase> DetectRestPhases(const IdentLog& log, int log_index,
                                        const RestDetectorOptions& options) {
  CheckIdentLog(log);
  CHECK_EQ(options.Validate(), "");
  std::vector<RestPhase> phases;
  const int n = log.samples();
  auto same_u = [&](int a, int b) {
    for (int j = 0; j < log.u.cols(); ++j) {
      if (std::abs(log.u(a, j) - log.u(b, j)) >
          options.u_tolerance * (1.0 + std::abs(log.u(b, j)))) {
        return false;
      }
    }
    return true;
  };
  int run_begin = 0;
  while (run_begin < n) {
    int run_end = run_begin + 1;
    while (run_end < n && same_u(run_end, run_end - 1)) ++run_end;
    // Walk back from the run's last sample while q stays within the threshold.
    const int last = run_end - 1;
    int k = last;
    while (k - 1 >= run_begin &&
           (log.q.row(k - 1) - log.q.row(last)).cwiseAbs().maxCoeff() <= options.q_threshold) {
      --k;
    }
    if (log.t[last] - log.t[k] >= options.dwell && last > k) {
      RestPhase p;
      p.log = log_index;
      p.begin = k + static_cast<int>(options.discard_fraction * (run_end - k));
      p.end = run_end;
      p.q = log.q.middleRows(p.begin, run_end - p.begin).colwise().mean().transpose();
      p.u = log.u.row(last).transpose();
      phases.push_back(p);
    }
    run_begin = run_end;
  }
  return phases;
}

}  // namespace softdob
