#ifndef SOFTDOB_IDENTIFICATION_IDENT_LOG_H_
#define SOFTDOB_IDENTIFICATION_IDENT_LOG_H_
// Logs for identification and the rest-phase detector.
//
// A log is the CSV layout of problems/ (simulator.h LogColumns, twin.h TwinLogColumns):
// columns t [s], q0..q{nq-1} [m], u0..u{nu-1} [N m or Pa]; extra columns are ignored.
#include <string>
#include <vector>
#include <Eigen/Core>

namespace softdob {

struct IdentLog {
  std::string name;    // file name or a label, for messages
  Eigen::VectorXd t;   // samples [s], strictly increasing
  Eigen::MatrixXd q;   // samples x nq [m]
  Eigen::MatrixXd u;   // samples x nu
  int samples() const { return static_cast<int>(t.size()); }
};

// Reads a log. Throws InputError (file, line, field) when the file is unreadable, t is
// missing or not strictly increasing, the q or u columns are missing or their count is not
// nq / nu ("expected N, got M"), the log has fewer than min_samples rows, or (max_gap > 0)
// two samples are more than max_gap [s] apart.
IdentLog ReadIdentLog(const std::string& path, int nq, int nu, int min_samples = 10,
                      double max_gap = 0.0);

// CHECKs that t, q, u have consistent rows (programmer error otherwise).
void CheckIdentLog(const IdentLog& log);

struct RestDetectorOptions {
  // A sample belongs to a rest phase when the input has been constant (|u_k - u_{k-1}| <=
  // u_tolerance * (1 + |u_k|), per input) and every coordinate stays within q_threshold
  // [m] of the phase's last sample until the input changes (or the log ends).
  double q_threshold = 1e-4;
  // Minimum duration of a rest phase [s].
  double dwell = 1.0;
  double u_tolerance = 1e-9;
  // Fraction of each detected phase dropped at its start, in [0, 1): the tail of the
  // settling transient that is already within q_threshold would bias the mean posture
  // (by up to ~ q_threshold * settling time / phase duration).
  double discard_fraction = 0.5;
  // Returns "" when valid, else what is wrong.
  std::string Validate() const;
};

// A rest phase: samples [begin, end) of log `log`, the mean posture and the (constant)
// input over it.
struct RestPhase {
  int log = 0;
  int begin = 0;
  int end = 0;
  Eigen::VectorXd q;  // nq, mean over the phase
  Eigen::VectorXd u;  // nu
  int samples() const { return end - begin; }
};

// Rest phases of one log, in time order: within each run of constant input, the longest
// tail over which q stays within q_threshold of the run's last sample, kept when it lasts at
// least `dwell`, then its first discard_fraction dropped. A run that ends while q still moves gives no phase.
std::vector<RestPhase> DetectRestPhases(const IdentLog& log, int log_index,
                                        const RestDetectorOptions& options);

}  // namespace softdob

#endif  // SOFTDOB_IDENTIFICATION_IDENT_LOG_H_
