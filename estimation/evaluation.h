#ifndef SOFTDOB_ESTIMATION_EVALUATION_H_
#define SOFTDOB_ESTIMATION_EVALUATION_H_

// The evaluation protocol (issue 16, item 3; docs/evaluation.md): softdob is
// scored only from what its CLI softdob_estimate writes (events.csv, estimate.csv), matched
// to the simulator's ground truth (contacts.csv and the log's per-sample true force) by
// time overlap. The definitions below ARE the protocol; tests/estimation/evaluation_test.cc
// checks each of them.
//
// Contacts and events. A true contact c spans [c.t_on, c.t_off] (first / last sample with
// ||f_true|| above the truth threshold); an event e spans [e.t_start, e.t_end] (events.csv).
// tol = EvaluationOptions::onset_tolerance [s].
//  - e STARTS IN c when  c.t_on - tol <= e.t_start <= c.t_off.
//  - Matching: contacts are taken in order of t_on (ties: list order), events in order of
//    t_start (ties: file order). Each contact's match is the first event that starts in it
//    and has not been matched to an earlier contact: one event matches at most one contact,
//    the first it starts in (an event starting in two overlapping contacts is the earlier
//    contact's; the later one gets the next event starting in it, if any).
//  - c is DETECTED when it has a match; then
//        delay          = e.t_detect - c.t_on   [s] (negative when declared before the onset)
//        duration error = e.t_end    - c.t_off  [s]
//  - c is MASKED when no event at all starts in it but an event that began earlier,
//    e.t_start < c.t_on - tol, is still open at its onset, e.t_end >= c.t_on (the observer's
//    output from a previous contact or transient had not decayed). Masked is not detected.
//  - c is MISSED otherwise (no event starts in it and none covers its onset, or the only
//    events starting in it were matched to earlier contacts).
//  - detection_rate = detected / contacts (0 when there are no contacts).
//  - e is FALSE when it overlaps no contact's window [c.t_on - tol, c.t_off + tol]
//    (closed intervals: e.t_start <= c.t_off + tol and e.t_end >= c.t_on - tol).
//    An event that overlaps a window but matches no contact (a second event in one
//    contact, a split) is EXTRA: neither matched nor false.
//  - observed_minutes = (t_truth(last) - t_truth(first)) / 60; false_events_per_minute =
//    false_events / observed_minutes (0 when observed_minutes is 0).
// Localisation, for each detected contact whose event carries one (events.csv with the
// `segment` column), ambiguous ones included unless options.skip_ambiguous:
//  - segment hit: e.segment == c.segment (both 1-based); segment_accuracy = segment_hits /
//    localised (0 when none);
//  - arc error = |(e.segment - 1 + e.s) - (c.segment - 1 + c.s)| [segment lengths along the
//    body]: a point at the tip of segment 1 and one at the base of segment 2 are 0 apart;
//  - f_true = the mean truth force over the event's plateau [t_plateau_from, t_plateau_to]
//    (the window its contact load averaged) when events.csv has one, else the truth force
//    at the truth sample nearest to e.t_peak (ties: the earlier);
//    when ||f_true|| >= options.min_true_force [N] (and > 0):
//        force ratio      = ||e.force|| / ||f_true||
//        direction cosine = e.force . f_true / (||e.force|| ||f_true||)  (0 when e.force = 0)
//    otherwise neither is recorded for that contact;
//  - with the inference: COVERED when the true arc (c.segment - 1 + c.s) lies in the event's
//    credible set; ONE-SEGMENT when the set lies in one segment (its hit: that segment is
//    the true one); FLAGGED when e.flags != 0; OVER 3X when the force is scored, not
//    flagged, and force ratio > 3.
// No field of Evaluation is ever NaN: rates over empty sets are 0 and the per-contact lists
// are empty.
//
// Contact-free per-sample statistics (EvaluateContactFree), on estimate.csv's columns over
// the SCORED samples (a mask, or the samples whose t lies in one of the [t0, t1) windows):
//  - false_alarm_rate = (samples with above_on = 1) / scored samples: compare with the
//    detector's --false_alarm_rate alpha (contact_detector.h: the per-sample marginal
//    exceedance probability);
//  - nees = mean of `statistic` = tau_hat^T Sigma^-1 tau_hat: chi-square(nq) has mean nq,
//    so nees / nq = 1 when Sigma is consistent (the samples are correlated, time constant
//    ~1/gamma: do not read a chi-square band of the mean as if they were independent);
//  - mean_force_error = mean of ||PREFIXf_hat0..2|| [N] (the true force is zero).
// All are 0 when no sample is scored.
//
// Files: contacts.csv (columns contact, kind, t_on, t_off, segment, s, f0, f1, f2; contact
// is the row's 1-based position, kind 0 push, 1 pole, 2 table), written by the MuJoCo twin
// (problems/mujoco_twin.h) and read here; events.csv and estimate.csv as written by
// estimation/tools/softdob_estimate.cc. Readers throw InputError (problems/errors.h)
// naming file, line and column.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "problems/csv_table.h"
#include "problems/robot_model.h"

namespace softdob {

// One true contact (from the simulator's truth).
struct TrueContact {
  double t_on = 0.0;   // [s] first sample with ||f_true|| above the truth threshold
  double t_off = 0.0;  // [s] last such sample (>= t_on)
  int segment = 1;     // 1-based physical segment of the contact point
  double s = 0.5;      // fraction along that segment in [0, 1]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N] representative true force in S_0
                                                    // (mean over the contact's middle half)
  std::string kind = "push";                        // "push", "pole", "table"
};

// contacts.csv's kind code: "push" 0, "pole" 1, "table" 2; anything else -1 (e.g. "log",
// a contact found in a log's truth by ContactsFromTruth).
int ContactKindCode(const std::string& kind);
// The inverse; "" for a code outside 0..2.
std::string ContactKindName(int code);

// One row of events.csv (softdob_estimate), the fields the protocol scores.
struct ScoredEvent {
  int event = 0;                // events.csv's 1-based id
  double t_start = 0.0;         // [s] first sample above the ON threshold
  double t_detect = 0.0;        // [s] declared
  double t_end = 0.0;           // [s] end (the last sample when still open at the end of the log)
  double t_peak = 0.0;          // [s] sample of largest statistic
  double peak_statistic = 0.0;  // d2 at t_peak
  double peak_tau_norm = 0.0;   // ||tau_hat(t_peak)|| [N]
  double max_tau_norm = 0.0;    // [N]
  // Localisation (events.csv written with --localise; localised = false otherwise).
  bool localised = false;
  int segment = 0;                                  // 1-based
  double s = 0.0;                                   // fraction along the segment in [0, 1]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // [m] in S_0
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N] in S_0, the localised force
  double chi2 = 0.0;
  double residual = 0.0;  // [N]
  bool ambiguous = false;
  // The contact inference (events.csv's later columns; has_inference false without them).
  bool has_inference = false;
  double t_plateau_from = 0.0, t_plateau_to = 0.0;  // [s] the settled window averaged
  int flags = 0;              // AmbiguityFlag bits (contact_inference.h)
  double set_width = 0.0;     // [segment lengths]
  int set_segment = 0;        // 1-based when the credible set lies in one segment, else 0
  double f_lo = 0.0, f_hi = 0.0;  // [N] |f| over the credible set
  // The credible set's arc intervals [segment lengths from the base]; from posterior.csv
  // (ReadCredibleSets), else the hull [set_lo, set_hi] of events.csv.
  std::vector<std::pair<double, double>> credible;
};

struct EvaluationOptions {
  // [s] >= 0: an event starting up to this long before t_on still belongs to the contact;
  // it also widens each contact's window for the false-event test on both sides.
  double onset_tolerance = 0.2;
  // [N] >= 0: truth below this at an event's peak: no force ratio / direction for it.
  double min_true_force = 0.05;
  // Leave ambiguous localisations out of the segment, arc and force figures.
  bool skip_ambiguous = false;
  bool IsValid(std::string* error) const;
};

enum class MatchStatus { kDetected, kMasked, kMissed };

// The outcome for one true contact. Event indices are 0-based positions in the events
// vector passed to EvaluateEvents (not events.csv's id).
struct EventMatch {
  int contact = -1;  // index into the contacts vector
  int event = -1;    // its matched event, -1 none
  MatchStatus status = MatchStatus::kMissed;
  int masked_by = -1;           // kMasked: the earliest event covering the onset; -1 otherwise
  double delay = 0.0;           // [s] kDetected only (0 otherwise)
  double duration_error = 0.0;  // [s] kDetected only
  bool localised = false;       // its event carries a (scored) localisation
  bool segment_hit = false;
  double arc_error = 0.0;                            // [segment lengths] when localised
  bool force_scored = false;                         // ||f_true(t_peak)|| >= min_true_force
  double force_ratio = 0.0, direction_cosine = 0.0;  // when force_scored
  bool set_scored = false;   // the event carries a credible set
  bool covered = false;      // the true arc lies in it
  bool one_segment = false;  // the set lies in one segment
  bool flagged = false;
};

struct Evaluation {
  int contacts = 0, detected = 0, masked = 0, missed = 0;
  double detection_rate = 0.0;  // detected / contacts (masked contacts are not detected)
  // Per detected contact, in the contacts' t_on order [s].
  std::vector<double> delays;           // t_detect - t_on
  std::vector<double> duration_errors;  // t_end - t_off
  int events = 0;
  int false_events = 0;                  // overlap no contact's [t_on - tol, t_off + tol]
  int extra_events = 0;                  // overlap a window but match no contact
  double observed_minutes = 0.0;         // [min] duration of the scored log(s)
  double false_events_per_minute = 0.0;  // [1/min]
  int localised = 0, segment_hits = 0;
  // Detected contacts whose event's localisation is flagged ambiguous (counted also when
  // skip_ambiguous leaves them out of `localised`).
  int ambiguous = 0;
  double segment_accuracy = 0.0;          // segment_hits / localised
  std::vector<double> arc_errors;         // [segment lengths]
  std::vector<double> force_ratios;       // |f_loc| / |f_true(t_peak)|
  std::vector<double> direction_cosines;  // cosine between f_loc and f_true(t_peak)
  // The inference's figures over localised detections with a credible set.
  int set_scored = 0, covered = 0;        // coverage = covered / set_scored
  std::vector<double> set_widths;         // [segment lengths]
  int one_segment = 0, one_segment_hits = 0;
  int flagged = 0;
  int unflagged_over_3x = 0;              // force ratio > 3 on an unflagged event
  // Contact-free time of the log (outside every true [t_on, t_off]) and the part of it
  // inside an event's [t_start, t_end] [s]: events that tile a run cover most of it.
  double free_seconds = 0.0, free_seconds_in_events = 0.0;
  double free_share_in_events = 0.0;      // free_seconds_in_events / free_seconds
  // One per contact, in the order of the contacts vector (after Accumulate: each part's,
  // with indices into that part's own lists).
  std::vector<EventMatch> matches;
  // Per event (same order as the events vector): its matched contact (-1 none), whether
  // it is false.
  std::vector<int> event_contact;
  std::vector<bool> event_false;
};

// Scores events against true contacts by the rules above. t_truth (N, increasing) and
// f_truth (N x 3, [N] in S_0) are the truth log's per-sample time and force (e.g. log.csv's
// t and f_ext0..2); N = 0 is allowed (no force figures, observed_minutes 0). CHECKs the
// sizes (f_truth N x 3) and options.IsValid.
Evaluation EvaluateEvents(const std::vector<TrueContact>& contacts,
                          const std::vector<ScoredEvent>& events, const Eigen::VectorXd& t_truth,
                          const Eigen::MatrixXd& f_truth, const EvaluationOptions& options = {});

// True contacts from a log's per-sample truth (softdob_twin's and softdob_simulate's logs
// carry f_ext0..2 and p_ext0..2 but no contacts.csv), the MuJoCo twin's rule: maximal runs
// of ||f|| > threshold [N], gaps up to merge_gap [s] merged; t_on / t_off their first and
// last sample; force the mean over the run's middle half; segment and s the body point
// nearest to p at the run's largest-force sample, at that sample's q (q_clean when the log
// has it: the truth), searched on a grid of 101 fractions per segment (s to 0.01); kind
// "log". t (N), q (N x nq), f and p (N x 3). CHECKs sizes.
std::vector<TrueContact> ContactsFromTruth(const Model& model, const Eigen::VectorXd& t,
                                           const Eigen::MatrixXd& q, const Eigen::MatrixXd& f,
                                           const Eigen::MatrixXd& p, double threshold = 0.01,
                                           double merge_gap = 0.3);

// The per-contact table of softdob_estimate's contacts.csv and summary.json (issue 22): one
// row per true contact (the contacts vector's order) with its EventMatch by the rules above,
// columns
//   contact (1-based), kind (0 push, 1 pole, 2 table), t_on, t_off [s], segment, s (the
//   truth), f_true_norm [N] (||c.force||), status (0 detected, 1 masked, 2 missed),
//   event (events.csv's id of the matched event, or of the masking one; 0 none),
//   delay, duration_error [s], localised, segment_right (0/1), arc_error [segments],
//   force_scored, force_ratio, direction_cosine;
// fields that do not apply (a missed contact's delay, an unscored force) are 0, flagged by
// status, localised and force_scored.
std::vector<std::string> ContactScoreColumns();
Eigen::MatrixXd ContactScoreTable(const std::vector<TrueContact>& contacts,
                                  const std::vector<ScoredEvent>& events,
                                  const Evaluation& evaluation);
// "detected", "masked", "missed".
const char* MatchStatusName(MatchStatus status);

// Adds a part (another log) to a total: counts, minutes and lists add up, the rates are
// recomputed from the sums.
void Accumulate(const Evaluation& part, Evaluation* total);

struct SampleStats {
  int samples = 0;   // scored samples
  int nq = 0;        // tau_hat columns in the table (the chi-square dof of `statistic`)
  int above_on = 0;  // scored samples with above_on = 1
  double false_alarm_rate = 0.0;  // above_on / samples
  double nees = 0.0;              // mean statistic (compare with nq)
  double nees_per_dof = 0.0;      // nees / nq (1 when consistent)
  double mean_force_error = 0.0;  // [N] mean ||PREFIXf_hat|| over scored samples
};

// Half-open time windows [t0, t1) [s], each t0 <= t1 (CHECKed).
using TimeWindows = std::vector<std::pair<double, double>>;

// Scores the samples of estimate.csv whose t lies in one of the windows.
// force_prefix: "" for f_hat0..2 (--point), "tipK_" for tipK_f_hat0..2. Throws InputError
// (naming the file) when a needed column (t, tau_hat0, statistic, above_on, the force
// columns) is missing.
SampleStats EvaluateContactFree(const CsvTable& estimate, const TimeWindows& windows,
                                const std::string& force_prefix = "");
// The same with mask[k]: sample k is scored (size estimate.rows(), CHECKed). A separate
// name: a braced single window would be ambiguous between the two overloads.
SampleStats EvaluateContactFreeMasked(const CsvTable& estimate, const std::vector<bool>& mask,
                                      const std::string& force_prefix = "");
// mask[k] = t[k] lies in one of the windows.
std::vector<bool> WindowMask(const Eigen::VectorXd& t, const TimeWindows& windows);

// The median (mean of the two middle values for an even count); NaN for an empty list.
// The one copy: benchmarks/reproduce/claim_util.h uses it too.
double Median(std::vector<double> values);

// events.csv. Header only (no events) is valid. Throws InputError (file, line, column)
// on a missing column, t_detect or t_end before t_start, t_peak outside [t_start, t_end],
// and with localisation a segment that is not an integer >= 1, s outside [0, 1], an
// ambiguous flag other than 0 / 1.
std::vector<ScoredEvent> ReadEvents(const std::string& path);
std::vector<ScoredEvent> EventsFromTable(const CsvTable& table);
// posterior.csv (estimator_io.h) into the events' credible sets (ScoredEvent::credible,
// by events.csv's id). Throws InputError on a missing column or an event id not in events.
void ReadCredibleSets(const std::string& path, std::vector<ScoredEvent>* events);

// contacts.csv. Header only is valid. Throws InputError (file, line, column) on a missing
// column, contact not the row's 1-based position, kind not 0/1/2, t_off < t_on, a segment
// that is not an integer >= 1, s outside [0, 1].
std::vector<TrueContact> ReadContacts(const std::string& path);
std::vector<TrueContact> ContactsFromTable(const CsvTable& table);
// Writes contacts.csv (full precision, atomically: csv_table.h WriteCsv). CHECKs each
// kind is known.
void WriteContacts(const std::string& path, const std::vector<TrueContact>& contacts);

}  // namespace softdob

#endif  // SOFTDOB_ESTIMATION_EVALUATION_H_
