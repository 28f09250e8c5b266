# Pass bands of softdob_reproduce's claims (issue 16). softdob_reproduce exits 1 when a claim
# is outside the band of its run's kind (`full`, or `quick` for --quick; NaN is outside),
# has no entry here, or, in a run of all groups, an entry names an id the run did not
# produce; 2 when this file is malformed. One exact claim id per entry:
#   ID:
#     full: [lo, hi]     # inclusive; .inf / -.inf for an open side (not both)
#     quick: [lo, hi]
#     why: "where the band comes from"   (one line)
#     goal: [lo, hi]     # where the claim has a goal: the region it aims at (.inf: open)
# The rule (bands_test.py checks it for every entry; scripts/heldout_bands.py writes the
# heldout.* entries by it):
#  - A claim with a goal carries `goal:`. Where the measured value meets the goal, the band
#    is the goal. Where it does not, the band is the hull of the goal's region and the
#    measured value -+ a margin: a one-sided goal (>= 0.95) gives [measured - margin, 1],
#    an interval goal ([0.85, 1.15]) gives [min(0.85, measured - m), max(1.15, measured + m)].
#    So reaching the goal always passes, and moving away from it past the margin fails.
#  - No lower bound of 0 where the goal lies above 0 (a detector that never fires, a rate
#    that must be positive, must fail).
#  - A descriptive claim (no goal) keeps measured -+ margin, and its `why` says "no goal".
# Margins: for a value the seeds fix (every claim here is deterministic for a seed) a few %
# for round-off, compiler and platform (CVODE's adaptive steps, Ceres, the GP's
# hyperparameter search); wider where a small count or a posture-level bias makes the value
# jump under a small change. A band is never widened to let a run pass. Bands hold for
# seed 1 and the evaluation seeds of docs/evaluation.md; another --seed or --heldout_seeds
# may leave the measured ones. Measured by `softdob_reproduce --out=/tmp/rep_full` and
# `--quick`.

# --- detect (claims_detect.cc): detection, NEES, localisation on the PCC twin -----------
detect.false_alarm_rate:
  full: [0.001, 0.02]
  quick: [0, 0.03]
  why: "no goal (alpha = 1 % is the detector's setting; the claim reports the per-sample rate it gives, set by a few postures' bias, so no region is aimed at); nominal alpha = 1 %; measured 0.41 % (full, 30 postures) / 0 (quick, 6): the error is a bias per posture, so the rate moves by a factor ~2 between posture sets (README of benchmarks/reproduce) and is all-or-nothing over 6; band full 1/10 .. 2x nominal, quick <= 3x nominal (a covariance a few times too small gives more)"
detect.false_events_per_min:
  full: [0, 2]
  quick: [0, 2]
  why: "no goal; measured 0.67 (full: 4 events in 360 s) / 0 (quick, 72 s); bound 2 per minute, 3 Poisson sd above the full count (10 events), at most 2 events in the quick run"
detect.nees_mean.contact_free:
  full: [7.667, 10.44]
  quick: [6.135, 12.41]
  goal: [7.667, 10.44]
  why: "goal: the 95 % band of the mean of n independent chi2(9) values, chi2(9n)/n quantiles, n = 36 (full; the goal field) / 7 (quick, whose own goal band is the wider quick band); met (8.44 / 7.54, re-measured after the pole claims moved to the protocol: unchanged)"
detect.nees_mean.constant_force:
  full: [6.761, 11.56]
  quick: [5.931, 12.70]
  goal: [6.761, 11.56]
  why: "goal: the chi2(9n)/n 95 % band, n = 12 (full; the goal field) / 6 (quick, whose own goal band is the wider quick band); met (8.82 / 7.42, unchanged)"
detect.delay_s:
  full: [0.2, 0.53]
  quick: [0.2, 0.54]
  why: "no goal; lower: the detector's 0.2 s minimum duration after the first exceedance (faster means the event logic broke); upper: measured median 0.415 s (full, the 36 pushes of the evaluation pole sets 210-212 detected by EvaluateEvents' rule) / 0.38 s (quick, 12, set 210) + 27 % / + 43 %, the margins of the bands on the former sets 0-2 (a tuning set since issue 18)"
detect.pole_detection_rate:
  full: [1, 1]
  quick: [1, 1]
  goal: [1, 1]
  why: "goal: the paper's 100 %; met: 36/36 (full, sets 210-212) / 12/12 (quick, set 210) pushes detected by EvaluateEvents' rule (an event starting in t_on - 0.2 s .. t_off, one per push; masked pushes not detected), 0 masked, 0 false events"
detect.pole_masked_contacts:
  full: [0, 0]
  quick: [0, 0]
  goal: [0, 0]
  why: "goal: no push covered only by an earlier push's event (EvaluateEvents' masked, counted as not detected); met: 0 (full, 36 pushes) / 0 (quick, 12)"
localise.segment_accuracy:
  full: [0.95, 1]
  quick: [0.9, 1]
  goal: [0.95, 1]
  why: "goal: issue 8's >= 0.95 (right segment over all pushes, a push not detected counts wrong); full: met, 36/36 = 1 on the evaluation pole sets 210-212 (drawn after issue 18; the former sets 0-2 informed the junction rule and the detector's baseline fix), so the band is the goal; quick: 11/12 = 0.917 (set 210), not met: [0.917 - margin, 1] with the margin allowing no second miss (10/12 = 0.833 fails)"
localise.arc_error:
  full: [-.inf, 0.1]
  quick: [-.inf, 0.21]
  why: "no goal; measured median 0.0644 (full, the 36 detected pushes, sets 210-212) / 0.1415 (quick, 12, set 210) segment lengths + 50 %: segment-1 pushes are ambiguous along s, so the median of 12 jumps; a wrong segment costs >= 0.5"
localise.force_ratio:
  full: [0.59, 1.15]
  quick: [0.60, 1.15]
  goal: [0.85, 1.15]
  why: "goal [0.85, 1.15], not met: the raw ||f localised|| / ||f_true|| at the event's own peak (no lag correction from the true onset since the truth-timing review) is 0.6416 (full, median of the 6 unambiguous pushes with true ||f|| >= 0.05 N at the peak, sets 210-212) / 0.6542 (quick, 2, set 210): the observer has reached ~1 - exp(-0.5 x 2.1) = 0.65 by the release, where the events peak; band [measured - 0.05, 1.15] for both (one push more or less scored, as a peak falls a sample before or after the release, moves the median of 6 values in 0.58..0.69 by ~0.03)"

# --- ident (claims_ident.cc): issue 21, standard errors and the full-dynamics cost ----
ident.full_dynamics_cost_ratio.paper_arm:
  goal: [1, 10]
  full: [1, 10]
  quick: [1, 10]
  why: "goal (issue 21: <= 10x; lower 1: the full fit never costs less than model (2)'s), met in both runs, so both bands are the goal (the quick band was measured 0.6x .. 1.5x before the band rule); this session, with other builds on the 2 cores: 7.44 and 8.56 (full), 7.12 and 5.23 (quick). Full: met since session 11: 8.43 and 8.52 in two runs, 8.58 in session 12 on a fresh machine of the same kind (full, 60 s log: SDIRK2 at 2 steps per sample, 5 Gauss-Newton iterations, 0 rejected, against model (2)'s 6), 8.1-9.1 (median 8.2) in identification_benchmark's CostRatio on the same machine, so the margin is 10-20 %; it was 33 with the whole state Jacobian held over 10 samples (22 iterations); lower 1: the full fit never costs less than model (2)'s. Quick: measured 5.09, 5.12 and 5.19 (its first 15 s: 11 iterations, 5 rejected, most in the first window, which has no sample before it to measure its start velocity), band 0.6x .. 1.5x. A CPU-time ratio, so machine-dependent (cache, vector units, compiler): another machine may leave the band without a code change"
ident.full_dynamics_cost_ratio.soft_arm:
  goal: [1, 10]
  full: [1, 10]
  quick: [1, 10]
  why: "goal (issue 21: <= 10x; lower 1 as for the paper arm), met in both runs, so both bands are the goal (the quick band was measured 0.6x .. 1.5x before the band rule); this session, with other builds on the 2 cores: 3.46 and 3.89 (full), 2.04 and 1.93 (quick). Full: met: 3.62 and 3.67 in two runs, 3.87 in session 12 on a fresh machine (116 s training log, 5 iterations; 3.58-3.68 in identification_benchmark's CostRatio; 8.3-8.9 before session 11); lower 1: the full fit never costs less than model (2)'s. Quick: measured 1.94, 1.97 and 2.00 on the log's first 32 s (model (2) needs 2.1 s there, 19 iterations), band 0.6x .. 1.5x. A CPU-time ratio: machine-dependent, another machine may leave the band without a code change"
ident.se_calibration.soft_arm.damping_median:
  goal: [0.5, 2]
  full: [0.5, 2]
  quick: [0.5, 2]
  why: "goal (issue 21: spread across seeded repeats of the log within [0.5, 2] x the reported error), for the sandwich error's median over the 6 dampings, met on the identification evaluation range (offset 200): 1.129 (full, 16 repeats, each spread +- 18 %) / 1.426 (quick, 6 repeats of 5 holds, +- 32 %); the tuning ranges gave 0.919 (offset 0) and 1.08 (offset 100)"
ident.se_calibration.soft_arm.damping_worst:
  goal: [1, 1.725]
  full: [1, 3.096]
  quick: [1, 3.536]
  why: "goal: the largest max(spread / SE, SE / spread) over the 6 dampings (sandwich) within 1.725, the factor F with P(1/F <= s / sigma <= F) = 1 - 0.05 / 6 for a sample sd of R = 16 normal draws (chi2(15)), so a calibrated SE passes with >= 95 % whatever the dampings' correlation (at R = 6, the quick run's, F = 3.12); the mean sandwich's own scatter (per-repeat sd 10-60 % of it on the tuning ranges, so 2-15 % for the mean of 16) is left out, which would widen F to about 2 for the noisiest row. Not met: 2.948 (full: damping.q0, the sandwich 2.9x too large; segments 1-2 along gravity, biased by model (2)'s missing inertia) / 3.367 (quick, damping.q0 again, above even R = 6's 3.12); band the hull of the goal and measured + 5 % (the seeds fix the value; Ceres and round-off); tuning ranges: 5.21 (offset 0, damping.q0), 4.53 (offset 100, damping.q2)"
ident.se_calibration.soft_arm.stiffness_worst:
  goal: [1, 1.725]
  full: [1, 1.725]
  quick: [1, 2.259]
  why: "goal: as damping_worst's (the largest max(spread / SE, SE / spread) over the 6 stiffnesses, sandwich, within 1.725, a calibrated SE's 95 % factor at R = 16), met: 1.553 (full, stiffness.q3, the SE too small); quick 2.151 (stiffness.q4, too small) is within R = 6's allowance 3.12 but not the goal, band the hull of the goal and measured + 5 %; tuning ranges 1.12 (offset 0), 1.41 (offset 100); the classic SE gives 5.4 (full, stiffness.q5 too large)"
ident.se_calibration.soft_arm.classic_damping_median:
  full: [4.541, 5.019]
  quick: [5.132, 5.672]
  why: "measured, no goal (descriptive: the classic SE, which the old all-parameter median of 1.33 (full) let pass, is too small for the dampings): median spread / classic SE over the 6 dampings 4.780 (full) / 5.402 (quick) on the evaluation range, +- 5 % (the seeds fix it); tuning ranges 4.25 (offset 0), 3.88 (offset 100)"
ident.se_calibration.soft_arm.classic_damping_worst:
  full: [10.79, 11.93]
  quick: [13.80, 15.25]
  why: "measured, no goal (descriptive): the classic SE's worst max(spread / SE, SE / spread) over the 6 dampings, 11.36 (full, damping.q0 too small) / 14.52 (quick, damping.q2 too small) on the evaluation range, +- 5 %; tuning ranges 7.66 (offset 0), 7.67 (offset 100)"

# --- observers (claims_observers.cc): the paper's Simulations 1 and 2, Theorem 1 ---------
sim1.max_steady_state_error.constant:
  full: [0, 2.0e-5]
  quick: [0, 2.0e-6]
  goal: [0, 0]
  why: "paper: 'always zero'; measured 6.6e-6 (full) / 3.7e-7 (quick): CVODE's tolerance and the transient still decaying 15 s after the step; bound 3x / 5x the measured (an observer that does not converge leaves 1e-3 and more)"
sim1.max_steady_state_error.variable:
  full: [0, 2.0e-5]
  quick: [0, 2.0e-6]
  goal: [0, 0]
  why: "paper: 'always zero'; measured 6.75e-6 (full) / 4.1e-7 (quick); bound 3x / 5x the measured, as for .constant"
sim1.crosstalk_peak.constant:
  full: [0.2599, 0.2705]
  quick: [0.2599, 0.2705]
  why: "no goal; measured 0.2652 N (deterministic, the same in both runs) +- 2 %; the paper's claim is only that (12)'s peak is lower: see .variable"
sim1.crosstalk_peak.variable:
  full: [0.0969, 0.1009]
  quick: [0.0969, 0.1009]
  why: "no goal; measured 0.09888 N (deterministic) +- 2 %; the paper's claim, (12) rejects cross-talk better, holds while it stays under .constant's band (0.26)"
sim2.max_steady_state_error.constant:
  full: [0, 5.0e-8]
  quick: [0, 5.0e-8]
  goal: [0, 0]
  why: "paper: 'always zero'; measured 8.9e-9 (full) / 8.4e-9 (quick); bound ~5x the measured (round-off of the integrator's tolerance)"
sim2.max_steady_state_error.variable:
  full: [0, 1.0e-7]
  quick: [0, 1.0e-7]
  goal: [0, 0]
  why: "paper: 'always zero'; measured 1.97e-8 (full) / 1.87e-8 (quick); bound ~5x the measured"
sim2.crosstalk_peak.constant:
  full: [0.2599, 0.2705]
  quick: [0.2599, 0.2705]
  why: "no goal; the same run as Simulation 1 before 15 s: measured 0.2652 N +- 2 %"
sim2.crosstalk_peak.variable:
  full: [0.0969, 0.1009]
  quick: [0.0969, 0.1009]
  why: "no goal; the same run as Simulation 1 before 15 s: measured 0.09888 N +- 2 %"
theorem1.closed_form_max_error:
  full: [0, 5.50e-5]
  quick: [0, 5.50e-5]
  goal: [0, 0]
  why: "goal: the closed form (eq. 7) exactly; measured 5.344e-5 N at 100 Hz (deterministic; second order in the sample interval), band the hull of 0 and measured + 3 %: a wrong correction term of eq. (12) gives 3e-2 N"

# --- tuning (claims_tuning.cc): issue 7's tuned gain schedule ------------------------------
tune.transient_error_ratio:
  full: [0, 0.7]
  quick: [0, 0.85]
  goal: [0, 0.7]
  why: "full: issue 7's goal, >= 30 % lower transient error (ratio <= 0.7; measured 0.633); quick (30 evaluations, 12 s budget): measured 0.765, goal not met, bound +11 %; both runs end on their evaluation count, not the time budget, on this machine"
tune.false_alarms:
  full: [0, 0]
  quick: [0, 1]
  goal: [0, 0]
  why: "full: goal, no false detection before contact (measured 0); quick: measured 1 with the short tuning budget (the paper's gains: 6), so at most 1"

# --- twin (claims_twin.cc): the learned observer, identification, table and pole ---------
twin.gp_error_without:
  full: [0.0999, 0.1105]
  quick: [0.1229, 0.1358]
  why: "no goal (the paper's 1.27 N is in-sample on the real arm: descriptive); measured 0.1052 N (full) / 0.1293 N (quick, 4 held-out holds) +- 5 % (GP hyperparameter search and CVODE)"
twin.gp_error_with:
  full: [0.1042, 0.1152]
  quick: [0.1268, 0.1402]
  why: "no goal (descriptive, as .without); measured 0.1097 N (full) / 0.1335 N (quick) +- 5 %; the paper's 0.07 N is in-sample (see _insample); out of sample the GP does not help on the twin"
twin.gp_error_without_insample:
  full: [0.1227, 0.1356]
  quick: [0.1227, 0.1356]
  why: "no goal (the paper's 1.27 N is descriptive on the twin); measured 0.1291 N (both runs) +- 5 %"
twin.gp_error_with_insample:
  full: [0.01377, 0.01521]
  quick: [0.01377, 0.01521]
  why: "no goal (the paper's 0.07 N is descriptive on the twin); measured 0.01449 N (both runs) +- 5 %; in-sample the GP removes 89 % of the error (paper: 0.07 of 1.27 N)"
twin.gp_error_with_gated:
  full: [0.1021, 0.1129]
  quick: [0.1229, 0.1358]
  why: "no goal of its own value (issue 19's is a ratio to twin.gp_error_without, checked in the note); measured 0.1075 N (full) / 0.1293 N (quick) +- 5 %, the twin's margins; issue 19's goal, <= 1.1 x twin.gp_error_without, is met (1.02 full, 1.00 quick; ungated 1.04 / 1.03): at the held-out holds the gate leaves nearly the nominal observer"
twin.gp_error_with_insample_gated:
  full: [0.01376, 0.0152]
  quick: [0.01376, 0.0152]
  why: "no goal of its own value (issue 19's is a reduction ratio, in the note); measured 0.01448 N (both runs) +- 5 %; the gate keeps the in-sample gain (8.92 x, ungated 8.91 x); issue 19's goal of >= 10 x is not met, with or without the gate: the 9 single-sample targets carry the mocap noise through gamma0 D (README, noise priors)"
ident.stiffness_rel_error:
  full: [0.02548, 0.02816]
  quick: [0.02548, 0.02816]
  why: "measured, no goal: 0.02682 (both runs) +- 5 % (Ceres, CVODE)"
ident.actuation_rel_error:
  full: [0.02915, 0.03221]
  quick: [0.02915, 0.03221]
  why: "measured, no goal: 0.03068 (both runs) +- 5 %"
ident.damping_rel_error:
  full: [0.3138, 0.3468]
  quick: [0.3138, 0.3468]
  why: "measured, no goal: 0.3303 (both runs) +- 5 %: damping is weakly excited on the twin's protocol"
twin.gp_error_without_identified:
  full: [0.0980, 0.1084]
  quick: [0.1191, 0.1316]
  why: "no goal; measured 0.1032 N (full) / 0.1254 N (quick) +- 5 %"
twin.gp_error_with_identified:
  full: [0.1066, 0.1178]
  quick: [0.1300, 0.1437]
  why: "no goal; measured 0.1122 N (full) / 0.1369 N (quick) +- 5 %"
twin.table.force_no_contact:
  full: [0.0248, 0.0274]
  quick: [0.0248, 0.0274]
  why: "no goal (the paper's 'converges to ~0' has no number); paper: converges to ~0; measured 0.02613 N (both runs) +- 5 %"
twin.table.force_contact:
  full: [0.1025, 0.1133]
  quick: [0.1025, 0.1133]
  why: "no goal (the paper's 'clearly non-zero' has no number); paper: clearly non-zero; measured 0.1079 N (both runs) +- 5 %, 4x force_no_contact"
twin.table.direction:
  full: [0.98, 1]
  quick: [0.98, 1]
  goal: [0.98, 1]
  why: "goal: the paper's direction along the y axis, within 11 degrees (met, so the band is the goal); y component of a unit vector, measured 0.9956 (both runs): the paper's -y in its mirrored frame (see the note); >= 0.98 is within 11 degrees of the axis"
twin.pole.detection_rate:
  full: [1, 1]
  quick: [1, 1]
  goal: [1, 1]
  why: "goal: the paper's 100 %; met: 24/24 (full, evaluation pole sets 215, 216) / 12/12 (quick, set 215) pushes detected by EvaluateEvents' rule from the library estimator's own events, 0 masked"
twin.pole.false_alarms:
  full: [0, 0]
  quick: [0, 0]
  goal: [0, 0]
  why: "goal: no event overlapping no push; met: 0 (full, 2 sets) / 0 (quick, 1)"
twin.pole.alignment_pos.mean:
  full: [0.962, 1]
  quick: [0.948, 0.987]
  why: "no goal (the paper's 0.95 is over its contact samples: descriptive); measured 0.9816 (full, 7 scored pushes of sets 215, 216) / 0.9672 (quick, 4, set 215) +- 2 %, capped at 1: the cosine between the force localised at the event's own peak and the true force at that sample"
twin.pole.alignment_pos.std:
  full: [0.0313, 0.0521]
  quick: [0.0471, 0.0786]
  why: "no goal (paper 0.12, descriptive); measured 0.0417 (full, 7 pushes) / 0.0629 (quick, 4) +- 25 %: a spread of 4-7 per-push cosines, which one push more or less scored (a peak a sample after the release finds no true force) moves"
twin.pole.alignment_neg.mean:
  full: [0.977, 1]
  quick: [0.977, 1]
  why: "no goal (the paper's 0.92 is descriptive); measured 0.9967 (full, 7 scored pushes) / 0.9971 (quick, 4) +- 2 %, capped at 1"
twin.pole.alignment_neg.std:
  full: [0.00181, 0.00302]
  quick: [0.00349, 0.00581]
  why: "no goal (paper 0.08, descriptive); measured 0.002416 (full, 7 pushes) / 0.00465 (quick, 4) +- 25 %, as alignment_pos.std"
theorem3.variance_ratio:
  full: [0.97, 1.03]
  quick: [0.95, 1.05]
  goal: [1, 1]
  why: "Theorem 3: ratio 1; the sample variance of the OU output over T s has relative sd sqrt(2 / (gamma T)) per output, ~0.6 % (full, 1000 s) / 1.3 % (quick, 200 s) over 6 outputs: band ~5 / 4 sd (measured 1.010 / 1.007)"

# docs/evaluation.md. Not yet good (issues 18, 19 move them): measured with this code, seed
# 1, full and --quick runs of `softdob_reproduce --only=heldout`; margins for the discrete
# counts of 16-44 contacts and the per-posture biases; the real-time factor has the goal.

# --- heldout (claims_heldout.cc): the MuJoCo twins, issue 18's targets where met (generated from the full and --quick runs by scripts/heldout_bands.py; see each why) ---
heldout.paper_arm.arc_error:
  full: [0.1602, 0.2975]
  quick: [0.1552, 0.4093]
  why: "measured 0.2288 (full) / 0.2823 (quick), not a goal; margins as for issue 16's bands"
heldout.paper_arm.delay_s:
  full: [0.469, 0.871]
  quick: [0.374, 0.986]
  why: "measured 0.67 (full) / 0.68 (quick), not a goal; the goal (issue 18: median delay <= 0.5 s) is not met; margins as for issue 16's bands"
heldout.paper_arm.detection_rate:
  full: [0.6955, 0.8955]
  quick: [0.6, 0.9]
  why: "measured 0.7955 (full) / 0.75 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.paper_arm.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  why: "goal (issue 18: >= 0.95); met: 0.9868 (full) / 0.9536 (quick)"
heldout.paper_arm.duration_error_s:
  full: [0.0, 0.5]
  quick: [0.0, 0.5]
  why: "goal (issue 18: median <= 0.5 s); met: 0.08466 (full) / 0.135 (quick)"
heldout.paper_arm.false_alarm_rate:
  full: [0.0, 0.003667]
  quick: [0.0002616, 0.004262]
  why: "measured 0.001667 (full) / 0.002262 (quick), not a goal; the goal (issue 18: within [0.5 %, 2 %] for the nominal 1 %) is not met; margins as for issue 16's bands"
heldout.paper_arm.false_events_per_min:
  full: [0.0, 1.0]
  quick: [0.0, 1.0]
  why: "goal (issue 18: <= 1 false event per minute); met: 0.2542 (full) / 0.4688 (quick)"
heldout.paper_arm.force_ratio_median:
  full: [0.9359, 1.738]
  quick: [0.7619, 2.009]
  why: "measured 1.337 (full) / 1.385 (quick), not a goal; the goal (issue 18: within [0.85, 1.15]) is not met; margins as for issue 16's bands"
heldout.paper_arm.gp_coverage:
  full: [6.53, 12.13]
  quick: [4.285, 11.3]
  why: "measured 9.328 (full) / 7.792 (quick), not a goal; margins as for issue 16's bands"
heldout.paper_arm.gp_coverage_rich:
  full: [0.05067, 0.0941]
  quick: [0.2035, 0.5364]
  why: "measured 0.07238 (full) / 0.3699 (quick), not a goal; margins as for issue 16's bands"
heldout.paper_arm.gp_error_insample_reduction:
  full: [4.656, 6.984]
  quick: [4.074, 7.566]
  why: "measured 5.82 (full) / 5.82 (quick), not a goal; the goal (issue 19: in-sample reduction >= 10x) is not met; margins as for issue 16's bands"
heldout.paper_arm.gp_error_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  why: "goal (issue 19: <= 1.1 with the paper's 9 holds); met: 0.9991 (full) / 0.9983 (quick)"
heldout.paper_arm.gp_error_ratio_rich:
  full: [0.0, 0.5]
  quick: [0.0, 0.5]
  why: "goal (issue 19: <= 0.5 after the richer training protocol); met: 0.3111 (full) / 0.2882 (quick)"
heldout.paper_arm.gp_error_with:
  full: [0.09085, 0.1363]
  quick: [0.08862, 0.1646]
  why: "measured 0.1136 (full) / 0.1266 (quick), not a goal; margins as for issue 16's bands"
heldout.paper_arm.gp_error_without:
  full: [0.09093, 0.1364]
  quick: [0.08877, 0.1649]
  why: "measured 0.1137 (full) / 0.1268 (quick), not a goal; margins as for issue 16's bands"
heldout.paper_arm.gp_error_worst_hold_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  why: "goal (issue 19: <= 1.1 at every held-out posture); met: 1 (full) / 1 (quick)"
heldout.paper_arm.gp_error_worst_hold_ratio_rich:
  full: [1.029, 1.543]
  quick: [0.4773, 0.8864]
  why: "measured 1.286 (full) / 0.6818 (quick), not a goal; the goal (issue 19: no held-out posture above 1.1) is not met; margins as for issue 16's bands"
heldout.paper_arm.masked_contacts:
  full: [2.0, 8.0]
  quick: [0.0, 4.0]
  why: "measured 5 (full) / 1 (quick), not a goal; the goal (issue 18: no masked contact) is not met; margins as for issue 16's bands"
heldout.paper_arm.momentum.arc_error:
  full: [0.1409, 0.2618]
  quick: [0.1621, 0.4273]
  why: "measured 0.2013 (full) / 0.2947 (quick), not a goal; margins as for issue 16's bands"
heldout.paper_arm.momentum.delay_s:
  full: [0.4655, 0.8645]
  quick: [0.396, 1.044]
  why: "measured 0.665 (full) / 0.72 (quick), not a goal; the goal (issue 18: median delay <= 0.5 s) is not met; margins as for issue 16's bands"
heldout.paper_arm.momentum.detection_rate:
  full: [0.7182, 0.9182]
  quick: [0.6625, 0.9625]
  why: "measured 0.8182 (full) / 0.8125 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.paper_arm.momentum.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  why: "goal (issue 18: >= 0.95); met: 0.983 (full) / 0.9865 (quick)"
heldout.paper_arm.momentum.duration_error_s:
  full: [0.0, 0.5]
  quick: [0.0, 0.5]
  why: "goal (issue 18: median <= 0.5 s); met: 0.09626 (full) / 0.1 (quick)"
heldout.paper_arm.momentum.false_alarm_rate:
  full: [0.001988, 0.005988]
  quick: [2.357e-05, 0.004024]
  why: "measured 0.003988 (full) / 0.002024 (quick), not a goal; the goal (issue 18: within [0.5 %, 2 %] for the nominal 1 %) is not met; margins as for issue 16's bands"
heldout.paper_arm.momentum.false_events_per_min:
  full: [0.0, 1.0]
  quick: [0.0, 1.0]
  why: "goal (issue 18: <= 1 false event per minute); met: 0.7627 (full) / 0.4688 (quick)"
heldout.paper_arm.momentum.force_ratio_median:
  full: [0.869, 1.614]
  quick: [1.188, 3.131]
  why: "measured 1.241 (full) / 2.159 (quick), not a goal; the goal (issue 18: within [0.85, 1.15]) is not met; margins as for issue 16's bands"
heldout.paper_arm.momentum.masked_contacts:
  full: [0.0, 0.0]
  quick: [0.0, 0.0]
  why: "goal (issue 18: no masked contact); met: 0 (full) / 0 (quick)"
heldout.paper_arm.momentum.nees_moving:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  why: "goal (issue 18: [0.5, 2] x nq = 9); met: 7.173 (full) / 6.21 (quick)"
heldout.paper_arm.momentum.nees_resting:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  why: "goal (issue 18: [0.5, 2] x nq = 9); met: 9.475 (full) / 11.72 (quick)"
heldout.paper_arm.momentum.segment_accuracy:
  full: [0.5944, 0.7944]
  quick: [0.4654, 0.7654]
  why: "measured 0.6944 (full) / 0.6154 (quick), not a goal; the goal (issue 18: >= 0.9) is not met; margins as for issue 16's bands"
heldout.paper_arm.nees_moving:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  why: "goal (issue 18: [0.5, 2] x nq = 9); met: 7.117 (full) / 6.315 (quick)"
heldout.paper_arm.nees_resting:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  why: "goal (issue 18: [0.5, 2] x nq = 9); met: 9.378 (full) / 11.58 (quick)"
heldout.paper_arm.nominal.arc_error:
  full: [0.1283, 0.2383]
  quick: [0.1425, 0.3756]
  why: "measured 0.1833 (full) / 0.259 (quick), not a goal; margins as for issue 16's bands"
heldout.paper_arm.nominal.delay_s:
  full: [0.462, 0.858]
  quick: [0.3603, 0.9498]
  why: "measured 0.66 (full) / 0.655 (quick), not a goal; the goal (issue 18: median delay <= 0.5 s) is not met; margins as for issue 16's bands"
heldout.paper_arm.nominal.detection_rate:
  full: [0.6955, 0.8955]
  quick: [0.6, 0.9]
  why: "measured 0.7955 (full) / 0.75 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.paper_arm.nominal.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  why: "goal (issue 18: >= 0.95); met: 0.9868 (full) / 0.9534 (quick)"
heldout.paper_arm.nominal.duration_error_s:
  full: [0.0, 0.5]
  quick: [0.0, 0.5]
  why: "goal (issue 18: median <= 0.5 s); met: 0.08467 (full) / 0.135 (quick)"
heldout.paper_arm.nominal.false_alarm_rate:
  full: [0.0, 0.003667]
  quick: [0.0002616, 0.004262]
  why: "measured 0.001667 (full) / 0.002262 (quick), not a goal; the goal (issue 18: within [0.5 %, 2 %] for the nominal 1 %) is not met; margins as for issue 16's bands"
heldout.paper_arm.nominal.false_events_per_min:
  full: [0.0, 1.0]
  quick: [0.0, 1.0]
  why: "goal (issue 18: <= 1 false event per minute); met: 0.2542 (full) / 0.4688 (quick)"
heldout.paper_arm.nominal.force_ratio_median:
  full: [0.9359, 1.738]
  quick: [0.5667, 1.494]
  why: "measured 1.337 (full) / 1.03 (quick), not a goal; the goal (issue 18: within [0.85, 1.15]) is not met; margins as for issue 16's bands"
heldout.paper_arm.nominal.masked_contacts:
  full: [2.0, 8.0]
  quick: [0.0, 4.0]
  why: "measured 5 (full) / 1 (quick), not a goal; the goal (issue 18: no masked contact) is not met; margins as for issue 16's bands"
heldout.paper_arm.nominal.nees_moving:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  why: "goal (issue 18: [0.5, 2] x nq = 9); met: 7.119 (full) / 6.307 (quick)"
heldout.paper_arm.nominal.nees_resting:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  why: "goal (issue 18: [0.5, 2] x nq = 9); met: 9.377 (full) / 11.58 (quick)"
heldout.paper_arm.nominal.segment_accuracy:
  full: [0.6143, 0.8143]
  quick: [0.5167, 0.8167]
  why: "measured 0.7143 (full) / 0.6667 (quick), not a goal; the goal (issue 18: >= 0.9) is not met; margins as for issue 16's bands"
heldout.paper_arm.realtime_factor:
  full: [10, .inf]
  quick: [10, .inf]
  why: "goal: at least 10x real time per CPU second (issue 16); met: 17.9 (full) / 16.3 (quick) on a loaded 2-core VM"
heldout.paper_arm.segment_accuracy:
  full: [0.6143, 0.8143]
  quick: [0.5167, 0.8167]
  why: "measured 0.7143 (full) / 0.6667 (quick), not a goal; the goal (issue 18: >= 0.9) is not met; margins as for issue 16's bands"
heldout.soft_arm.arc_error:
  full: [0.1319, 0.245]
  quick: [0.122, 0.3217]
  why: "measured 0.1885 (full) / 0.2219 (quick), not a goal; margins as for issue 16's bands"
heldout.soft_arm.delay_s:
  full: [0.4445, 0.8255]
  quick: [0.3768, 0.9933]
  why: "measured 0.635 (full) / 0.685 (quick), not a goal; the goal (issue 18: median delay <= 0.5 s) is not met; margins as for issue 16's bands"
heldout.soft_arm.detection_rate:
  full: [0.5512, 0.7512]
  quick: [0.6, 0.9]
  why: "measured 0.6512 (full) / 0.75 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.soft_arm.direction_cosine_median:
  full: [0.2849, 0.4849]
  quick: [0.1401, 0.4401]
  why: "measured 0.3849 (full) / 0.2901 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.soft_arm.duration_error_s:
  full: [0.4357, 0.8092]
  quick: [0.1665, 0.439]
  why: "measured 0.6225 (full) / 0.3028 (quick), not a goal; the goal (issue 18: median <= 0.5 s) is not met; margins as for issue 16's bands"
heldout.soft_arm.false_alarm_rate:
  full: [0.004607, 0.008607]
  quick: [0.001571, 0.005571]
  why: "measured 0.006607 (full) / 0.003571 (quick), not a goal; the goal (issue 18: within [0.5 %, 2 %] for the nominal 1 %) is not met; margins as for issue 16's bands"
heldout.soft_arm.false_events_per_min:
  full: [1.246, 2.314]
  quick: [0.7734, 2.039]
  why: "measured 1.78 (full) / 1.406 (quick), not a goal; the goal (issue 18: <= 1 false event per minute) is not met; margins as for issue 16's bands"
heldout.soft_arm.force_ratio_median:
  full: [1.247, 2.315]
  quick: [1.107, 2.919]
  why: "measured 1.781 (full) / 2.013 (quick), not a goal; the goal (issue 18: within [0.85, 1.15]) is not met; margins as for issue 16's bands"
heldout.soft_arm.gp_coverage:
  full: [4.935, 9.166]
  quick: [4.087, 10.78]
  why: "measured 7.05 (full) / 7.432 (quick), not a goal; margins as for issue 16's bands"
heldout.soft_arm.gp_coverage_rich:
  full: [0.04356, 0.08089]
  quick: [0.1787, 0.4711]
  why: "measured 0.06222 (full) / 0.3249 (quick), not a goal; margins as for issue 16's bands"
heldout.soft_arm.gp_error_insample_reduction:
  full: [6.31, 9.465]
  quick: [5.521, 10.25]
  why: "measured 7.887 (full) / 7.887 (quick), not a goal; the goal (issue 19: in-sample reduction >= 10x) is not met; margins as for issue 16's bands"
heldout.soft_arm.gp_error_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  why: "goal (issue 19: <= 1.1 with the paper's 9 holds); met: 1 (full) / 1 (quick)"
heldout.soft_arm.gp_error_ratio_rich:
  full: [0.289, 0.4336]
  quick: [0.5377, 0.9986]
  why: "measured 0.3613 (full) / 0.7682 (quick), not a goal; the goal (issue 19: <= 0.5 after the richer training protocol) is not met; margins as for issue 16's bands"
heldout.soft_arm.gp_error_with:
  full: [0.02423, 0.03635]
  quick: [0.01269, 0.02357]
  why: "measured 0.03029 (full) / 0.01813 (quick), not a goal; margins as for issue 16's bands"
heldout.soft_arm.gp_error_without:
  full: [0.02423, 0.03635]
  quick: [0.01269, 0.02357]
  why: "measured 0.03029 (full) / 0.01813 (quick), not a goal; margins as for issue 16's bands"
heldout.soft_arm.gp_error_worst_hold_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  why: "goal (issue 19: <= 1.1 at every held-out posture); met: 1 (full) / 1 (quick)"
heldout.soft_arm.gp_error_worst_hold_ratio_rich:
  full: [0.685, 1.027]
  quick: [0.9836, 1.827]
  why: "measured 0.8562 (full) / 1.405 (quick), not a goal; the goal (issue 19: no held-out posture above 1.1) is not met; margins as for issue 16's bands"
heldout.soft_arm.masked_contacts:
  full: [0.0, 4.0]
  quick: [0.0, 5.0]
  why: "measured 1 (full) / 2 (quick), not a goal; the goal (issue 18: no masked contact) is not met; margins as for issue 16's bands"
heldout.soft_arm.momentum.arc_error:
  full: [0.1139, 0.2116]
  quick: [0.1413, 0.3726]
  why: "measured 0.1628 (full) / 0.257 (quick), not a goal; margins as for issue 16's bands"
heldout.soft_arm.momentum.delay_s:
  full: [0.42, 0.78]
  quick: [0.3685, 0.9715]
  why: "measured 0.6 (full) / 0.67 (quick), not a goal; the goal (issue 18: median delay <= 0.5 s) is not met; margins as for issue 16's bands"
heldout.soft_arm.momentum.detection_rate:
  full: [0.5512, 0.7512]
  quick: [0.6625, 0.9625]
  why: "measured 0.6512 (full) / 0.8125 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.soft_arm.momentum.direction_cosine_median:
  full: [0.3133, 0.5133]
  quick: [0.09372, 0.3937]
  why: "measured 0.4133 (full) / 0.2437 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.soft_arm.momentum.duration_error_s:
  full: [0.0, 0.5]
  quick: [0.0, 0.5]
  why: "goal (issue 18: median <= 0.5 s); met: 0.07099 (full) / 0.1582 (quick)"
heldout.soft_arm.momentum.false_alarm_rate:
  full: [0.005, 0.02]
  quick: [0.005, 0.02]
  why: "goal (issue 18: within [0.5 %, 2 %] for the nominal 1 %); met: 0.01214 (full) / 0.01452 (quick)"
heldout.soft_arm.momentum.false_events_per_min:
  full: [0.0, 1.0]
  quick: [0.0, 1.0]
  why: "goal (issue 18: <= 1 false event per minute); met: 0.7627 (full) / 0.4688 (quick)"
heldout.soft_arm.momentum.force_ratio_median:
  full: [1.83, 3.399]
  quick: [1.311, 3.455]
  why: "measured 2.615 (full) / 2.383 (quick), not a goal; the goal (issue 18: within [0.85, 1.15]) is not met; margins as for issue 16's bands"
heldout.soft_arm.momentum.masked_contacts:
  full: [0.0, 0.0]
  quick: [0.0, 0.0]
  why: "goal (issue 18: no masked contact); met: 0 (full) / 0 (quick)"
heldout.soft_arm.momentum.nees_moving:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  why: "goal (issue 18: [0.5, 2] x nq = 6); met: 5.781 (full) / 5.229 (quick)"
heldout.soft_arm.momentum.nees_resting:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  why: "goal (issue 18: [0.5, 2] x nq = 6); met: 6.084 (full) / 5.001 (quick)"
heldout.soft_arm.momentum.segment_accuracy:
  full: [0.5786, 0.7786]
  quick: [0.5423, 0.8423]
  why: "measured 0.6786 (full) / 0.6923 (quick), not a goal; the goal (issue 18: >= 0.9) is not met; margins as for issue 16's bands"
heldout.soft_arm.nees_moving:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  why: "goal (issue 18: [0.5, 2] x nq = 6); met: 5.253 (full) / 4.342 (quick)"
heldout.soft_arm.nees_resting:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  why: "goal (issue 18: [0.5, 2] x nq = 6); met: 5.953 (full) / 4.325 (quick)"
heldout.soft_arm.nominal.arc_error:
  full: [0.1364, 0.2533]
  quick: [0.1477, 0.3895]
  why: "measured 0.1948 (full) / 0.2686 (quick), not a goal; margins as for issue 16's bands"
heldout.soft_arm.nominal.delay_s:
  full: [0.455, 0.845]
  quick: [0.3768, 0.9933]
  why: "measured 0.65 (full) / 0.685 (quick), not a goal; the goal (issue 18: median delay <= 0.5 s) is not met; margins as for issue 16's bands"
heldout.soft_arm.nominal.detection_rate:
  full: [0.5279, 0.7279]
  quick: [0.6, 0.9]
  why: "measured 0.6279 (full) / 0.75 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.soft_arm.nominal.direction_cosine_median:
  full: [0.2873, 0.4873]
  quick: [0.04998, 0.35]
  why: "measured 0.3873 (full) / 0.2 (quick), not a goal; the goal (issue 18: >= 0.95) is not met; margins as for issue 16's bands"
heldout.soft_arm.nominal.duration_error_s:
  full: [0.553, 1.027]
  quick: [0.1622, 0.4277]
  why: "measured 0.79 (full) / 0.295 (quick), not a goal; the goal (issue 18: median <= 0.5 s) is not met; margins as for issue 16's bands"
heldout.soft_arm.nominal.false_alarm_rate:
  full: [0.00475, 0.008821]
  quick: [0.002047, 0.006047]
  why: "measured 0.006785 (full) / 0.004047 (quick), not a goal; the goal (issue 18: within [0.5 %, 2 %] for the nominal 1 %) is not met; margins as for issue 16's bands"
heldout.soft_arm.nominal.false_events_per_min:
  full: [1.246, 2.314]
  quick: [0.5156, 1.359]
  why: "measured 1.78 (full) / 0.9375 (quick), not a goal; the goal (issue 18: <= 1 false event per minute) is not met; margins as for issue 16's bands"
heldout.soft_arm.nominal.force_ratio_median:
  full: [1.428, 2.652]
  quick: [1.306, 3.444]
  why: "measured 2.04 (full) / 2.375 (quick), not a goal; the goal (issue 18: within [0.85, 1.15]) is not met; margins as for issue 16's bands"
heldout.soft_arm.nominal.masked_contacts:
  full: [0.0, 5.0]
  quick: [0.0, 5.0]
  why: "measured 2 (full) / 2 (quick), not a goal; the goal (issue 18: no masked contact) is not met; margins as for issue 16's bands"
heldout.soft_arm.nominal.nees_moving:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  why: "goal (issue 18: [0.5, 2] x nq = 6); met: 5.298 (full) / 4.421 (quick)"
heldout.soft_arm.nominal.nees_resting:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  why: "goal (issue 18: [0.5, 2] x nq = 6); met: 6.002 (full) / 4.405 (quick)"
heldout.soft_arm.nominal.segment_accuracy:
  full: [0.6037, 0.8037]
  quick: [0.5167, 0.8167]
  why: "measured 0.7037 (full) / 0.6667 (quick), not a goal; the goal (issue 18: >= 0.9) is not met; margins as for issue 16's bands"
heldout.soft_arm.realtime_factor:
  full: [10, .inf]
  quick: [10, .inf]
  why: "goal: at least 10x real time per CPU second (issue 16); met: 33.2 (full) / 31.6 (quick) on a loaded 2-core VM"
heldout.soft_arm.segment_accuracy:
  full: [0.5786, 0.7786]
  quick: [0.5167, 0.8167]
  why: "measured 0.6786 (full) / 0.6667 (quick), not a goal; the goal (issue 18: >= 0.9) is not met; margins as for issue 16's bands"
