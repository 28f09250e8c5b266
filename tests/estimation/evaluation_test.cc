// The evaluation protocol (estimation/evaluation.h): every matching rule on hand-made
// contacts and events, the contact-free per-sample statistics, and the files.

#include "estimation/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "problems/csv_table.h"
#include "problems/errors.h"

namespace softdob {
namespace {

constexpr double kTol = 0.2;  // EvaluationOptions' default onset_tolerance [s]

TrueContact Contact(double t_on, double t_off, int segment = 1, double s = 0.5) {
  TrueContact c;
  c.t_on = t_on;
  c.t_off = t_off;
  c.segment = segment;
  c.s = s;
  return c;
}

ScoredEvent Event(double t_start, double t_detect, double t_end) {
  ScoredEvent e;
  e.t_start = t_start;
  e.t_detect = t_detect;
  e.t_end = t_end;
  e.t_peak = t_detect;
  return e;
}

ScoredEvent Localised(ScoredEvent e, int segment, double s, const Eigen::Vector3d& force,
                      double t_peak) {
  e.localised = true;
  e.segment = segment;
  e.s = s;
  e.force = force;
  e.t_peak = t_peak;
  return e;
}

// No truth samples: the matching rules need none.
Evaluation Score(const std::vector<TrueContact>& contacts, const std::vector<ScoredEvent>& events,
                 const EvaluationOptions& o = {}) {
  return EvaluateEvents(contacts, events, Eigen::VectorXd(0), Eigen::MatrixXd(0, 3), o);
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("evaluation_test_" + name)).string();
}

TEST(EvaluationTest, DetectedContactDelayIsFromDetectAndDurationErrorFromEnd) {
  // delay = t_detect - t_on = 0.3 (not t_start - t_on = 0.1, nor t_detect - t_start = 0.2);
  // duration error = t_end - t_off = 0.5 (not t_end - t_on = 1.5).
  const Evaluation ev = Score({Contact(1.0, 2.0)}, {Event(1.1, 1.3, 2.5)});
  EXPECT_EQ(ev.contacts, 1);
  EXPECT_EQ(ev.detected, 1);
  EXPECT_EQ(ev.masked, 0);
  EXPECT_EQ(ev.missed, 0);
  EXPECT_EQ(ev.detection_rate, 1.0);
  ASSERT_EQ(ev.delays.size(), 1u);
  EXPECT_DOUBLE_EQ(ev.delays[0], 1.3 - 1.0);
  ASSERT_EQ(ev.duration_errors.size(), 1u);
  EXPECT_DOUBLE_EQ(ev.duration_errors[0], 2.5 - 2.0);
  EXPECT_EQ(ev.false_events, 0);
  EXPECT_EQ(ev.extra_events, 0);
  ASSERT_EQ(ev.matches.size(), 1u);
  EXPECT_EQ(ev.matches[0].contact, 0);
  EXPECT_EQ(ev.matches[0].event, 0);
  EXPECT_EQ(ev.matches[0].status, MatchStatus::kDetected);
  EXPECT_EQ(ev.event_contact, std::vector<int>({0}));
}

TEST(EvaluationTest, OnsetToleranceBoundsAreInclusive) {
  // Contact A: an event starting exactly tol before t_on belongs to it (<=), declared before
  // the onset: a negative delay. Contact B: an event starting exactly at t_off belongs to it.
  const TrueContact a = Contact(5.0, 6.0), b = Contact(10.0, 11.0);
  const Evaluation ev =
      Score({a, b}, {Event(a.t_on - kTol, 4.9, 6.2), Event(b.t_off, 11.05, 11.3)});
  EXPECT_EQ(ev.detected, 2);
  ASSERT_EQ(ev.delays.size(), 2u);
  EXPECT_DOUBLE_EQ(ev.delays[0], 4.9 - 5.0);
  EXPECT_DOUBLE_EQ(ev.delays[1], 11.05 - 10.0);
  EXPECT_EQ(ev.false_events, 0);
}

TEST(EvaluationTest, EventBeyondToleranceIsNotAMatch) {
  // 0.25 s before t_on (tol 0.2): it does not start in the contact. Still open at the onset,
  // it masks it; over by then, it is false (window [9.8, 11.2]) and the contact is missed.
  const TrueContact c = Contact(10.0, 11.0);
  const Evaluation covering = Score({c}, {Event(9.75, 9.9, 10.5)});
  EXPECT_EQ(covering.detected, 0);
  EXPECT_EQ(covering.masked, 1);
  EXPECT_EQ(covering.matches[0].status, MatchStatus::kMasked);
  EXPECT_EQ(covering.matches[0].masked_by, 0);
  EXPECT_EQ(covering.false_events, 0);
  EXPECT_TRUE(covering.delays.empty());

  const Evaluation early = Score({c}, {Event(9.5, 9.6, 9.75)});
  EXPECT_EQ(early.detected, 0);
  EXPECT_EQ(early.masked, 0);
  EXPECT_EQ(early.missed, 1);
  EXPECT_EQ(early.false_events, 1);
  EXPECT_EQ(early.event_false, std::vector<bool>({true}));
  // A wider tolerance takes it in.
  EvaluationOptions wide;
  wide.onset_tolerance = 0.5;
  EXPECT_EQ(Score({c}, {Event(9.75, 9.9, 10.5)}, wide).detected, 1);
}

TEST(EvaluationTest, OneEventOverTwoContactsMatchesTheFirstAndMasksTheSecond) {
  // One long event from 0.9 s to 5 s: it starts in c1 only; c2's onset falls inside it.
  const Evaluation ev = Score({Contact(1.0, 2.0), Contact(3.0, 4.0)}, {Event(0.9, 1.1, 5.0)});
  EXPECT_EQ(ev.detected, 1);
  EXPECT_EQ(ev.masked, 1);
  EXPECT_EQ(ev.missed, 0);
  EXPECT_DOUBLE_EQ(ev.detection_rate, 0.5);  // masked is not detected
  EXPECT_EQ(ev.matches[0].event, 0);
  EXPECT_EQ(ev.matches[1].event, -1);
  EXPECT_EQ(ev.matches[1].masked_by, 0);
  EXPECT_EQ(ev.false_events, 0);
  EXPECT_EQ(ev.extra_events, 0);

  // A second event starting inside c2 (the detector's split): c2 is detected, not masked.
  const Evaluation split =
      Score({Contact(1.0, 2.0), Contact(3.0, 4.0)}, {Event(0.9, 1.1, 3.0), Event(3.05, 3.3, 4.4)});
  EXPECT_EQ(split.detected, 2);
  EXPECT_EQ(split.masked, 0);
  EXPECT_EQ(split.matches[1].event, 1);
  EXPECT_DOUBLE_EQ(split.delays[1], 3.3 - 3.0);
}

TEST(EvaluationTest, AnEventMatchesOnlyTheEarliestContactItStartsIn) {
  // A table contact [1, 3] and a push [2, 2.5] on top; the event at 2.1 starts in both.
  // Listed push first: matching goes by t_on, so the table (index 1) takes it.
  const std::vector<TrueContact> contacts = {Contact(2.0, 2.5), Contact(1.0, 3.0)};
  const Evaluation ev = Score(contacts, {Event(2.1, 2.3, 3.1)});
  EXPECT_EQ(ev.detected, 1);
  EXPECT_EQ(ev.matches[1].event, 0);
  EXPECT_EQ(ev.matches[0].event, -1);
  // The push: an event starts in it (taken), so it is neither detected nor masked.
  EXPECT_EQ(ev.matches[0].status, MatchStatus::kMissed);
  EXPECT_EQ(ev.masked, 0);
  EXPECT_EQ(ev.missed, 1);
  EXPECT_EQ(ev.event_contact, std::vector<int>({1}));
  EXPECT_DOUBLE_EQ(ev.delays[0], 2.3 - 1.0);

  // An earlier event (0.5 s to 2.05 s) also covers the push's onset: still missed, not
  // masked, because an event starts in the push (masked needs none to start in it). It
  // overlaps the table's window without a match: extra.
  const Evaluation covered = Score(contacts, {Event(0.5, 0.7, 2.05), Event(2.1, 2.3, 3.1)});
  EXPECT_EQ(covered.matches[1].event, 1);
  EXPECT_EQ(covered.matches[0].status, MatchStatus::kMissed);
  EXPECT_EQ(covered.matches[0].masked_by, -1);
  EXPECT_EQ(covered.masked, 0);
  EXPECT_EQ(covered.extra_events, 1);

  // A second event starting in both: the table has its match, so the push takes it.
  const Evaluation two = Score(contacts, {Event(2.1, 2.3, 3.1), Event(2.2, 2.4, 2.6)});
  EXPECT_EQ(two.detected, 2);
  EXPECT_EQ(two.matches[0].event, 1);
  EXPECT_EQ(two.matches[1].event, 0);
  // Per-contact lists in t_on order: the table's delay first, then the push's.
  EXPECT_DOUBLE_EQ(two.delays[0], 2.3 - 1.0);
  EXPECT_DOUBLE_EQ(two.delays[1], 2.4 - 2.0);
}

TEST(EvaluationTest, TheFirstEventStartingInAContactIsItsMatch) {
  // Events out of time order in the list: the earlier start (index 1) is the match, the
  // later one inside the same contact is extra, not false.
  const Evaluation ev = Score({Contact(1.0, 3.0)}, {Event(2.0, 2.2, 2.9), Event(1.1, 1.3, 1.8)});
  EXPECT_EQ(ev.matches[0].event, 1);
  EXPECT_DOUBLE_EQ(ev.delays[0], 1.3 - 1.0);
  EXPECT_EQ(ev.extra_events, 1);
  EXPECT_EQ(ev.false_events, 0);
  EXPECT_EQ(ev.event_contact, std::vector<int>({-1, 0}));
  EXPECT_EQ(ev.event_false, std::vector<bool>({false, false}));
}

TEST(EvaluationTest, FalseEventsOverlapNoWidenedWindow) {
  // Window [t_on - tol, t_off + tol] = [9.8, 12.2], closed on both sides.
  const TrueContact c = Contact(10.0, 12.0);
  const std::vector<ScoredEvent> events = {
      Event(9.0, 9.2, 9.79),              // ends before the window: false
      Event(9.0, 9.2, c.t_on - kTol),     // touches it: overlaps (extra)
      Event(c.t_off + kTol, 12.4, 13.0),  // starts on its end: overlaps (extra)
      Event(12.21, 12.4, 13.0),           // after it: false
  };
  Eigen::VectorXd t(3);
  t << 0.0, 60.0, 120.0;  // two minutes of log
  const Evaluation ev = EvaluateEvents({c}, events, t, Eigen::MatrixXd::Zero(3, 3), {});
  EXPECT_EQ(ev.events, 4);
  EXPECT_EQ(ev.false_events, 2);
  EXPECT_EQ(ev.extra_events, 2);
  EXPECT_EQ(ev.event_false, std::vector<bool>({true, false, false, true}));
  EXPECT_EQ(ev.detected, 0);
  EXPECT_EQ(ev.masked, 0);  // the touching event ends before t_on: it covers no onset
  EXPECT_EQ(ev.missed, 1);
  EXPECT_DOUBLE_EQ(ev.observed_minutes, 2.0);
  EXPECT_DOUBLE_EQ(ev.false_events_per_minute, 1.0);
}

TEST(EvaluationTest, SegmentAndArcErrorAcrossJunctions) {
  const Eigen::Vector3d f(0, 0, 1);
  const std::vector<TrueContact> contacts = {Contact(1, 2, 1, 0.95), Contact(3, 4, 3, 0.5),
                                             Contact(5, 6, 2, 0.0)};
  const std::vector<ScoredEvent> events = {
      // Tip of segment 1 against base of segment 2: wrong segment, 0.1 apart along the body.
      Localised(Event(1.0, 1.2, 2.1), 2, 0.05, f, 1.5),
      Localised(Event(3.0, 3.2, 4.1), 3, 0.25, f, 3.5),  // right segment, 0.25 off
      Localised(Event(5.0, 5.2, 6.1), 1, 1.0, f, 5.5),   // the same point: 0 apart
  };
  const Evaluation ev = Score(contacts, events);
  EXPECT_EQ(ev.localised, 3);
  EXPECT_EQ(ev.segment_hits, 1);
  EXPECT_DOUBLE_EQ(ev.segment_accuracy, 1.0 / 3.0);
  ASSERT_EQ(ev.arc_errors.size(), 3u);
  EXPECT_NEAR(ev.arc_errors[0], 0.1, 1e-12);
  EXPECT_NEAR(ev.arc_errors[1], 0.25, 1e-12);
  EXPECT_EQ(ev.arc_errors[2], 0.0);
  EXPECT_FALSE(ev.matches[0].segment_hit);
  EXPECT_TRUE(ev.matches[1].segment_hit);
  // No truth samples: no force figures.
  EXPECT_TRUE(ev.force_ratios.empty());
  EXPECT_TRUE(ev.direction_cosines.empty());

  // An event without localisation counts as detected, not as localised.
  const Evaluation plain = Score({contacts[0]}, {Event(1.0, 1.2, 2.1)});
  EXPECT_EQ(plain.detected, 1);
  EXPECT_EQ(plain.localised, 0);
  EXPECT_EQ(plain.segment_accuracy, 0.0);
}

TEST(EvaluationTest, AmbiguousLocalisationsCanBeLeftOut) {
  ScoredEvent amb = Localised(Event(1.0, 1.2, 2.1), 2, 0.5, Eigen::Vector3d(0, 0, 1), 1.5);
  amb.ambiguous = true;
  const std::vector<TrueContact> contacts = {Contact(1, 2, 1, 0.5), Contact(3, 4, 3, 0.5)};
  const std::vector<ScoredEvent> events = {
      amb, Localised(Event(3.0, 3.2, 4.1), 3, 0.5, Eigen::Vector3d(0, 0, 1), 3.5)};
  const Evaluation all = Score(contacts, events);
  EXPECT_EQ(all.localised, 2);
  EXPECT_EQ(all.ambiguous, 1);
  EXPECT_DOUBLE_EQ(all.segment_accuracy, 0.5);
  EvaluationOptions skip;
  skip.skip_ambiguous = true;
  const Evaluation clear = Score(contacts, events, skip);
  EXPECT_EQ(clear.detected, 2);  // still detected
  EXPECT_EQ(clear.localised, 1);
  EXPECT_EQ(clear.ambiguous, 1);
  EXPECT_DOUBLE_EQ(clear.segment_accuracy, 1.0);
  EXPECT_EQ(clear.arc_errors, std::vector<double>({0.0}));
}

TEST(EvaluationTest, ForceRatioAndCosineUseTheTruthAtTheEventsPeak) {
  // Truth every 0.5 s over [0, 10]; the peaks fall between samples.
  const int n = 21;
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 10.0);
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(n, 3);
  f.row(4) << 0, 0, 2;      // t = 2.0, nearest to the peak at 2.2
  f.row(5) << 4, 0, 0;      // t = 2.5
  f.row(12) << 0, 3, 0;     // t = 6.0: the peak at 6.25 is midway, the earlier sample wins
  f.row(13) << 0, 0, 3;     // t = 6.5
  f.row(16) << 0.04, 0, 0;  // t = 8.0: below min_true_force (0.05 N)
  f.row(18) << 0, 0, 1;     // t = 9.0
  std::vector<TrueContact> contacts = {Contact(1.5, 3.0), Contact(5.5, 7.0), Contact(7.5, 8.5),
                                       Contact(8.8, 9.5)};
  contacts[0].force = Eigen::Vector3d(3, 0, 0);  // the representative force is not used
  const std::vector<ScoredEvent> events = {
      Localised(Event(1.6, 1.8, 3.1), 1, 0.5, Eigen::Vector3d(0, 0.6, 0.8), 2.2),
      Localised(Event(5.6, 5.8, 7.1), 1, 0.5, Eigen::Vector3d(0, 1.5, 0), 6.25),
      Localised(Event(7.6, 7.8, 8.6), 1, 0.5, Eigen::Vector3d(1, 0, 0), 8.0),
      Localised(Event(8.9, 8.95, 9.6), 1, 0.5, Eigen::Vector3d::Zero(), 9.0),
  };
  const Evaluation ev = EvaluateEvents(contacts, events, t, f, {});
  EXPECT_EQ(ev.detected, 4);
  EXPECT_EQ(ev.localised, 4);
  // |(0, .6, .8)| / |(0, 0, 2)| = 0.5, cosine 0.8 / 1 = 0.8; |(0, 1.5, 0)| / 3 = 0.5,
  // cosine 1; contact 3 below 0.05 N: none; a zero estimate: ratio 0, cosine 0.
  ASSERT_EQ(ev.force_ratios.size(), 3u);
  ASSERT_EQ(ev.direction_cosines.size(), 3u);
  EXPECT_DOUBLE_EQ(ev.force_ratios[0], 0.5);
  EXPECT_DOUBLE_EQ(ev.direction_cosines[0], 0.8);
  EXPECT_DOUBLE_EQ(ev.force_ratios[1], 0.5);
  EXPECT_DOUBLE_EQ(ev.direction_cosines[1], 1.0);
  EXPECT_EQ(ev.force_ratios[2], 0.0);
  EXPECT_EQ(ev.direction_cosines[2], 0.0);
  EXPECT_FALSE(ev.matches[2].force_scored);
  EXPECT_TRUE(ev.matches[3].force_scored);
  EXPECT_DOUBLE_EQ(ev.observed_minutes, 10.0 / 60.0);
}

void ExpectFinite(const Evaluation& ev) {
  for (double v :
       {ev.detection_rate, ev.observed_minutes, ev.false_events_per_minute, ev.segment_accuracy}) {
    EXPECT_TRUE(std::isfinite(v)) << v;
  }
}

TEST(EvaluationTest, NothingToMatchGivesZerosNotNaN) {
  const Evaluation none = Score({}, {});
  ExpectFinite(none);
  EXPECT_EQ(none.detection_rate, 0.0);
  EXPECT_EQ(none.segment_accuracy, 0.0);
  EXPECT_EQ(none.false_events_per_minute, 0.0);
  EXPECT_EQ(none.observed_minutes, 0.0);

  const Evaluation missed = Score({Contact(1, 2), Contact(3, 4)}, {});
  ExpectFinite(missed);
  EXPECT_EQ(missed.detection_rate, 0.0);
  EXPECT_EQ(missed.missed, 2);
  EXPECT_TRUE(missed.delays.empty());

  // Only false events, on a log of one sample (0 minutes): a rate of 0, not inf.
  const Evaluation only_false = EvaluateEvents({}, {Event(1, 1.2, 2)}, Eigen::VectorXd::Zero(1),
                                               Eigen::MatrixXd::Zero(1, 3), {});
  ExpectFinite(only_false);
  EXPECT_EQ(only_false.false_events, 1);
  EXPECT_EQ(only_false.false_events_per_minute, 0.0);
}

TEST(EvaluationTest, AccumulateAddsCountsAndRecomputesRates) {
  Eigen::VectorXd t(2);
  t << 0.0, 30.0;
  const Eigen::MatrixXd f = Eigen::MatrixXd::Zero(2, 3);
  const Evaluation a =
      EvaluateEvents({Contact(1, 2)}, {Event(1.1, 1.3, 2.5), Event(20, 21, 22)}, t, f, {});
  const Evaluation b = EvaluateEvents({Contact(5, 6)}, {}, t, f, {});
  Evaluation total;
  Accumulate(a, &total);
  Accumulate(b, &total);
  EXPECT_EQ(total.contacts, 2);
  EXPECT_EQ(total.detected, 1);
  EXPECT_EQ(total.missed, 1);
  EXPECT_DOUBLE_EQ(total.detection_rate, 0.5);
  EXPECT_EQ(total.false_events, 1);
  EXPECT_DOUBLE_EQ(total.observed_minutes, 1.0);
  EXPECT_DOUBLE_EQ(total.false_events_per_minute, 1.0);
  EXPECT_EQ(total.delays.size(), 1u);
  EXPECT_EQ(total.matches.size(), 2u);
  EXPECT_EQ(total.event_contact.size(), 2u);
}

// estimate.csv rows t = 0..9 with two tau_hat columns (and their variances, which are not
// tau_hat columns), the detector's statistic and above_on, and two tip-force blocks.
CsvTable ContactFreeTable() {
  std::string text =
      "t,tau_hat0,tau_hat1,tip1_f_hat0,tip1_f_hat1,tip1_f_hat2,tip3_f_hat0,tip3_f_hat1,"
      "tip3_f_hat2,tau_hat_var0,tau_hat_var1,statistic,above_on,in_contact\n";
  // Scored by windows [2, 5) and [7, 8): t = 2, 3, 4, 7 (not 5 nor 8, the open ends).
  const double stat[10] = {100, 100, 1, 2, 3, 100, 100, 6, 100, 100};
  const int above[10] = {0, 1, 0, 1, 0, 1, 0, 0, 1, 0};
  const double tip3[10][3] = {{9, 9, 9}, {9, 9, 9}, {3, 4, 0}, {0, 0, 1}, {0, 0, 0},
                              {9, 9, 9}, {9, 9, 9}, {0, 0, 2}, {9, 9, 9}, {9, 9, 9}};
  for (int k = 0; k < 10; ++k) {
    text += std::to_string(k) + ",0,0,7,0,0," + std::to_string(tip3[k][0]) + "," +
            std::to_string(tip3[k][1]) + "," + std::to_string(tip3[k][2]) + ",1,1," +
            std::to_string(stat[k]) + "," + std::to_string(above[k]) + ",0\n";
  }
  return ParseCsv(text, "estimate.csv");
}

TEST(EvaluationTest, ContactFreeStatisticsOnWindows) {
  const CsvTable table = ContactFreeTable();
  const SampleStats st = EvaluateContactFree(table, {{2.0, 5.0}, {7.0, 8.0}}, "tip3_");
  EXPECT_EQ(st.samples, 4);
  EXPECT_EQ(st.nq, 2);
  EXPECT_EQ(st.above_on, 1);
  EXPECT_DOUBLE_EQ(st.false_alarm_rate, 0.25);
  EXPECT_DOUBLE_EQ(st.nees, (1.0 + 2.0 + 3.0 + 6.0) / 4.0);
  EXPECT_DOUBLE_EQ(st.nees_per_dof, 1.5);
  EXPECT_DOUBLE_EQ(st.mean_force_error, (5.0 + 1.0 + 0.0 + 2.0) / 4.0);
  // The other block.
  EXPECT_DOUBLE_EQ(EvaluateContactFree(table, {{2.0, 5.0}, {7.0, 8.0}}, "tip1_").mean_force_error,
                   7.0);
  // The same samples through a mask.
  const std::vector<bool> mask = WindowMask(table.Column("t"), {{2.0, 5.0}, {7.0, 8.0}});
  EXPECT_EQ(mask,
            std::vector<bool>({false, false, true, true, true, false, false, true, false, false}));
  EXPECT_DOUBLE_EQ(EvaluateContactFreeMasked(table, mask, "tip3_").nees, 3.0);
  // Every sample.
  const SampleStats all = EvaluateContactFreeMasked(table, std::vector<bool>(10, true), "tip3_");
  EXPECT_DOUBLE_EQ(all.false_alarm_rate, 0.4);
}

TEST(EvaluationTest, ContactFreeWithoutScoredSamplesOrColumns) {
  const CsvTable table = ContactFreeTable();
  const SampleStats none = EvaluateContactFree(table, {{20.0, 30.0}}, "tip3_");
  EXPECT_EQ(none.samples, 0);
  EXPECT_EQ(none.false_alarm_rate, 0.0);
  EXPECT_EQ(none.nees, 0.0);
  EXPECT_EQ(none.mean_force_error, 0.0);
  // No f_hat0 (the --point block) in this table.
  try {
    EvaluateContactFree(table, {{2.0, 5.0}}, "");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "estimate.csv");
    EXPECT_EQ(e.field(), "f_hat0");
  }
  // A run without detection (no covariance): no statistic to score.
  const CsvTable no_detection = ParseCsv("t,tau_hat0,f_hat0,f_hat1,f_hat2\n0,0,0,0,0\n", "e.csv");
  try {
    EvaluateContactFree(no_detection, {{0.0, 1.0}}, "");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "statistic");
  }
}

TEST(EvaluationTest, Median) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(Median({5.0}), 5.0);
  EXPECT_TRUE(std::isnan(Median({})));
}

TEST(EvaluationTest, ContactsFileRoundTrip) {
  std::vector<TrueContact> contacts(3);
  const char* kinds[3] = {"push", "pole", "table"};
  for (int i = 0; i < 3; ++i) {
    contacts[i] = Contact(1.0 / 3.0 + i, 2.0 / 7.0 + 1.5 + i, i + 1, 0.1 * i + 1.0 / 9.0);
    contacts[i].force = Eigen::Vector3d(0.1 * i, -1.0 / 3.0, 2.0 / 3.0 + i);
    contacts[i].kind = kinds[i];
  }
  const std::string path = TempPath("contacts.csv");
  WriteContacts(path, contacts);
  const CsvTable raw = ReadCsv(path);
  EXPECT_EQ(raw.columns, std::vector<std::string>({"contact", "kind", "t_on", "t_off", "segment",
                                                   "s", "f0", "f1", "f2"}));
  EXPECT_EQ(raw.data(2, 1), 2.0);  // table
  const std::vector<TrueContact> back = ReadContacts(path);
  ASSERT_EQ(back.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].t_on, contacts[i].t_on);
    EXPECT_EQ(back[i].t_off, contacts[i].t_off);
    EXPECT_EQ(back[i].segment, contacts[i].segment);
    EXPECT_EQ(back[i].s, contacts[i].s);
    EXPECT_EQ(back[i].force, contacts[i].force);
    EXPECT_EQ(back[i].kind, contacts[i].kind);
  }
  WriteContacts(path, {});
  EXPECT_TRUE(ReadContacts(path).empty());
  std::filesystem::remove(path);
}

TEST(EvaluationTest, ReadsEventsAsTheCliWritesThem) {
  // softdob_estimate's events.csv columns with --localise (runner_up_segment 0: none).
  const std::string path = TempPath("events.csv");
  WriteFileAtomic(path,
                  "event,t_start,t_detect,t_end,t_peak,peak_statistic,peak_tau_norm,"
                  "max_tau_norm,segment,s,p0,p1,p2,f0,f1,f2,f_norm,chi2,residual,ambiguous,"
                  "runner_up_segment,runner_up_s,runner_up_chi2\n"
                  "1,1.5,1.7,3.25,2,80.5,0.3,0.31,2,0.75,0.01,0.02,-0.2,0.5,-0.25,1,1.146,"
                  "4.5,0.002,1,0,0.5,0\n");
  const std::vector<ScoredEvent> ev = ReadEvents(path);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].event, 1);
  EXPECT_EQ(ev[0].t_start, 1.5);
  EXPECT_EQ(ev[0].t_detect, 1.7);
  EXPECT_EQ(ev[0].t_end, 3.25);
  EXPECT_EQ(ev[0].t_peak, 2.0);
  EXPECT_EQ(ev[0].peak_statistic, 80.5);
  EXPECT_EQ(ev[0].peak_tau_norm, 0.3);
  EXPECT_EQ(ev[0].max_tau_norm, 0.31);
  EXPECT_TRUE(ev[0].localised);
  EXPECT_EQ(ev[0].segment, 2);
  EXPECT_EQ(ev[0].s, 0.75);
  EXPECT_EQ(ev[0].point, Eigen::Vector3d(0.01, 0.02, -0.2));
  EXPECT_EQ(ev[0].force, Eigen::Vector3d(0.5, -0.25, 1.0));
  EXPECT_EQ(ev[0].chi2, 4.5);
  EXPECT_EQ(ev[0].residual, 0.002);
  EXPECT_TRUE(ev[0].ambiguous);
  // Without --localise, and with no events at all (header only).
  WriteFileAtomic(path,
                  "event,t_start,t_detect,t_end,t_peak,peak_statistic,peak_tau_norm,max_tau_norm\n"
                  "1,1.5,1.7,3.25,2,80.5,0.3,0.31\n");
  EXPECT_FALSE(ReadEvents(path).at(0).localised);
  WriteFileAtomic(
      path, "event,t_start,t_detect,t_end,t_peak,peak_statistic,peak_tau_norm,max_tau_norm\n");
  EXPECT_TRUE(ReadEvents(path).empty());
  std::filesystem::remove(path);
}

// The InputError of reading `text` as a file with `reader`, checked for file, line, field.
template <typename Reader>
void ExpectInputError(Reader reader, const std::string& name, const std::string& text, int line,
                      const std::string& field) {
  const std::string path = TempPath(name);
  WriteFileAtomic(path, text);
  try {
    reader(path);
    ADD_FAILURE() << "expected InputError for " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(path + ":" + std::to_string(line) + ": " + field),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

TEST(EvaluationTest, MalformedFilesNameFileLineAndColumn) {
  const std::string header = "contact,kind,t_on,t_off,segment,s,f0,f1,f2\n";
  // Line 4 (a comment line shifts the data): kind 3.
  ExpectInputError(ReadContacts, "bad_kind.csv",
                   header + "# truth of the twin\n1,0,1,2,1,0.5,0,0,1\n2,3,3,4,1,0.5,0,0,1\n", 4,
                   "kind");
  ExpectInputError(ReadContacts, "bad_cell.csv", header + "1,0,1,2,x,0.5,0,0,1\n", 2, "segment");
  ExpectInputError(ReadContacts, "bad_segment.csv", header + "1,0,1,2,0,0.5,0,0,1\n", 2, "segment");
  ExpectInputError(ReadContacts, "bad_s.csv", header + "1,0,1,2,1,1.5,0,0,1\n", 2, "s");
  ExpectInputError(ReadContacts, "bad_t_off.csv", header + "1,0,2,1,1,0.5,0,0,1\n", 2, "t_off");
  ExpectInputError(ReadContacts, "bad_id.csv", header + "2,0,1,2,1,0.5,0,0,1\n", 2, "contact");
  ExpectInputError(ReadContacts, "no_f2.csv", "contact,kind,t_on,t_off,segment,s,f0,f1\n", 1, "f2");
  const std::string eh =
      "event,t_start,t_detect,t_end,t_peak,peak_statistic,peak_tau_norm,max_tau_norm";
  ExpectInputError(ReadEvents, "bad_detect.csv", eh + "\n1,2,1.9,3,2.5,1,1,1\n", 2, "t_detect");
  ExpectInputError(ReadEvents, "bad_peak.csv", eh + "\n1,2,2.1,3,3.5,1,1,1\n", 2, "t_peak");
  ExpectInputError(ReadEvents, "bad_loc_segment.csv",
                   eh + ",segment,s,p0,p1,p2,f0,f1,f2,chi2,residual,ambiguous\n"
                        "1,2,2.1,3,2.5,1,1,1,1.5,0.5,0,0,0,0,0,1,1,0,0\n",
                   2, "segment");
  ExpectInputError(ReadEvents, "bad_ambiguous.csv",
                   eh + ",segment,s,p0,p1,p2,f0,f1,f2,chi2,residual,ambiguous\n"
                        "1,2,2.1,3,2.5,1,1,1,2,0.5,0,0,0,0,0,1,1,0,0.5\n",
                   2, "ambiguous");
  ExpectInputError(ReadEvents, "no_s.csv", eh + ",segment\n1,2,2.1,3,2.5,1,1,1,2\n", 1, "s");
}

}  // namespace
}  // namespace softdob
