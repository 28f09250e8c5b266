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
#    that must be positive, must fail). The one exception: a value measured as exactly 0
#    today, which the band must hold; its `why` says "measured 0" and what catches a
#    detector that never fires instead.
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
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal alpha = 1 %, not met: measured 0.41 % (full, 30 postures) / 0 (quick, 6): the error is a bias per posture, so the rate moves by a factor ~2 between posture sets (README of benchmarks/reproduce) and is all-or-nothing over 6; band the hull of the goal and full 1/4 of the measured, quick up to 3x nominal (a covariance a few times too small gives more); measured 0 in the quick run, so its band starts at 0: a detector that never fires fails detect.pole_detection_rate's band [1, 1] instead"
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
  full: [-.inf, 0.161]
  quick: [-.inf, 0.178]
  why: "no goal; measured median 0.1076 (full, the 36 detected pushes, sets 210-212) / 0.1187 (quick, 12, set 210) segment lengths + 50 %, with the contact inference on the settled load (docs/contact.md). The start-value localiser with the junction rule it replaced measured 0.0644 / 0.1415 here (its junction rule had been designed on sets 0-2 of this twin): a regression of this figure on the PCC twin, while its force ratio went from 0.64 to 0.91. Every push is flagged ambiguous at the default thresholds, so the median includes the flagged events' posterior-median points"
localise.force_ratio:
  full: [0.85, 1.15]
  quick: [0.85, 1.15]
  goal: [0.85, 1.15]
  why: "goal [0.85, 1.15], met: the median ||f localised|| / ||f_true||, f_true the truth's mean over the event's plateau, over every localised detected push (an ambiguous one reports the force at its posterior median): 0.914 (full, 36 pushes, sets 210-212) / 0.928 (quick, 12, set 210), so the band is the goal. Until the contact inference this was the raw force at the event's peak over the unambiguous pushes, 0.64 (the observer had reached ~65 % of a 2 s push by its release); every push is flagged now, so the unambiguous median is undefined"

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
  full: [0.972, 1]
  quick: [0.977, 1]
  why: "no goal (the paper's 0.95 is over its contact samples: descriptive); measured 0.9917 (full, sets 215, 216) / 0.9972 (quick, set 215) -2 %, capped at 1: the cosine between the localised force (the contact inference on the settled load) and the true force averaged over the same plateau"
twin.pole.alignment_pos.std:
  full: [0.00762, 0.0127]
  quick: [0.00297, 0.00495]
  why: "no goal (paper 0.12, descriptive); measured 0.01016 (full) / 0.00396 (quick) +- 25 %: a spread of per-push cosines near 1, which one push moves"
twin.pole.alignment_neg.mean:
  full: [0.969, 1]
  quick: [0.976, 1]
  why: "no goal (the paper's 0.92 is descriptive); measured 0.9883 (full) / 0.9963 (quick) -2 %, capped at 1"
twin.pole.alignment_neg.std:
  full: [0.0139, 0.0231]
  quick: [0.0037, 0.00617]
  why: "no goal (paper 0.08, descriptive); measured 0.01851 (full) / 0.004934 (quick) +- 25 %, as alignment_pos.std"
theorem3.variance_ratio:
  full: [0.97, 1.03]
  quick: [0.95, 1.05]
  goal: [1, 1]
  why: "Theorem 3: ratio 1; the sample variance of the OU output over T s has relative sd sqrt(2 / (gamma T)) per output, ~0.6 % (full, 1000 s) / 1.3 % (quick, 200 s) over 6 outputs: band ~5 / 4 sd (measured 1.010 / 1.007)"

# docs/evaluation.md. Not yet good (issues 18, 19 move them): measured with this code, seed
# 1, full and --quick runs of `softdob_reproduce --only=heldout`; margins for the discrete
# counts of 16-44 contacts and the per-posture biases; the real-time factor has the goal.

# --- heldout (claims_heldout.cc): the MuJoCo twins; generated from the full and --quick runs by scripts/heldout_bands.py (the rule in its docstring and this file's header) ---
heldout.mini_arm.above_level_share:
  full: [0.749, 0.949]
  quick: [0.7875, 1.0]
  why: "measured, no goal: 0.849 (full, mean over the evaluation seeds) / 0.9375 (quick); value +- margin"
heldout.mini_arm.arc_error:
  full: [0.0, 0.1]
  quick: [0.0, 0.5065]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.0904 (mean over the evaluation seeds, goal met), quick 0.3493 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.contact_model_error:
  full: [0.0, 0.0]
  quick: [0.02108, 0.05557]
  why: "measured, no goal: 0 (full, mean over the evaluation seeds) / 0.03833 (quick); value +- margin"
heldout.mini_arm.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.4]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.2133 (mean over the evaluation seeds, goal met), quick 0.24 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.detection_rate:
  full: [0.4626, 1.0]
  quick: [0.4125, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.5626 (mean over the evaluation seeds, goal not met), quick 0.5625 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.detection_rate_above_level:
  full: [0.4594, 1.0]
  quick: [0.45, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.5594 (mean over the evaluation seeds, goal not met), quick 0.6 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9955 (mean over the evaluation seeds, goal met), quick 0.9989 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.duration_error_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.05833 (mean over the evaluation seeds, goal met), quick 0.05 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.06667 (mean over the evaluation seeds, goal met), quick 0.05 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.false_alarm_rate:
  full: [0.005, 0.0416]
  quick: [0.005, 0.02917]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.032 (mean over the evaluation seeds, goal not met), quick 0.02012 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.false_events_per_min:
  full: [0.5, 2.629]
  quick: [0.5, 3.702]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 2.022 (mean over the evaluation seeds, goal not met), quick 2.553 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 4.35]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 2 (mean over the evaluation seeds, goal met), quick 3 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.false_events_per_min_holds:
  full: [0.5, 3.25]
  quick: [0.5, 3.625]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 2.5 (mean over the evaluation seeds, goal not met), quick 2.5 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.false_events_per_min_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1.5 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.false_events_per_min_table_no_contact:
  full: [0.5, 3.9]
  quick: [0.5, 4.35]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 3 (mean over the evaluation seeds, goal not met), quick 3 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.flagged_share:
  full: [0.4516, 0.6516]
  quick: [0.85, 1.0]
  why: "measured, no goal: 0.5516 (full, mean over the evaluation seeds) / 1 (quick); value +- margin"
heldout.mini_arm.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.7544, 1.989]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 0.9849 (mean over the evaluation seeds, goal met), quick 1.372 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.force_ratio_within:
  full: [0.5363, 1.0]
  quick: [0.2786, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.6363 (mean over the evaluation seeds, goal not met), quick 0.4286 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.free_time_in_events_share:
  full: [0.0, 0.2125]
  quick: [-0.08128, 0.2187]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.1125 (mean over the evaluation seeds, goal not met), quick 0.06872 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.gp_coverage:
  full: [10.61, 15.91]
  quick: [8.5, 15.79]
  why: "measured, no goal: 13.26 (full, mean over the evaluation seeds) / 12.14 (quick); value +- margin"
heldout.mini_arm.gp_coverage_rich:
  full: [0.02719, 0.04078]
  quick: [0.08225, 0.1527]
  why: "measured, no goal: 0.03398 (full, mean over the evaluation seeds) / 0.1175 (quick); value +- margin"
heldout.mini_arm.gp_error_insample_reduction:
  full: [10.0, .inf]
  quick: [10.0, .inf]
  goal: [10.0, .inf]
  why: "goal in-sample reduction >= 10x; full 13.69 (mean over the evaluation seeds, goal met), quick 13.69 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.gp_error_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  goal: [0.0, 1.1]
  why: "goal <= 1.1 with the paper's 9 holds (a guard: 1 while the gate is closed); full 1 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.gp_error_ratio_rich:
  full: [0.0, 0.5]
  quick: [0.0, 1.252]
  goal: [0.0, 0.5]
  why: "goal <= 0.5 after the richer training protocol; full 0.1039 (mean over the evaluation seeds, goal met), quick 0.9634 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.gp_error_with:
  full: [0.1898, 0.2847]
  quick: [0.134, 0.2488]
  why: "measured, no goal: 0.2373 (full, mean over the evaluation seeds) / 0.1914 (quick); value +- margin"
heldout.mini_arm.gp_error_without:
  full: [0.1898, 0.2847]
  quick: [0.134, 0.2488]
  why: "measured, no goal: 0.2373 (full, mean over the evaluation seeds) / 0.1914 (quick); value +- margin"
heldout.mini_arm.gp_error_worst_hold_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  goal: [0.0, 1.1]
  why: "goal <= 1.1 at every held-out posture; full 1 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.gp_error_worst_hold_ratio_rich:
  full: [0.0, 1.1]
  quick: [0.0, 1.76]
  goal: [0.0, 1.1]
  why: "goal no held-out posture above 1.1; full 0.4409 (mean over the evaluation seeds, goal met), quick 1.354 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.gp_gate_open_fraction:
  full: [0.0, 0.02]
  quick: [0.0, 0.02]
  why: "measured, no goal: 0 (full, mean over the evaluation seeds) / 0 (quick); value +- margin"
heldout.mini_arm.gp_gate_open_fraction_rich:
  full: [0.9, 1.0]
  quick: [0.7083, 0.9583]
  why: "measured, no goal: 1 (full, mean over the evaluation seeds) / 0.8333 (quick); value +- margin"
heldout.mini_arm.masked_contacts:
  full: [0.0, 17.67]
  quick: [0.0, 8.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 14.67 (mean over the evaluation seeds, goal not met), quick 5 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.above_level_share:
  full: [0.7569, 0.9569]
  quick: [0.7875, 1.0]
  why: "measured, no goal: 0.8569 (full, mean over the evaluation seeds) / 0.9375 (quick); value +- margin"
heldout.mini_arm.momentum.arc_error:
  full: [0.0, 0.1657]
  quick: [0.0, 0.2864]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.1274 (mean over the evaluation seeds, goal not met), quick 0.1975 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.contact_model_error:
  full: [0.004139, 0.007687]
  quick: [0.01532, 0.04038]
  why: "measured, no goal: 0.005913 (full, mean over the evaluation seeds) / 0.02785 (quick); value +- margin"
heldout.mini_arm.momentum.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.4]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.1633 (mean over the evaluation seeds, goal met), quick 0.14 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.detection_rate:
  full: [0.4486, 1.0]
  quick: [0.5375, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.5486 (mean over the evaluation seeds, goal not met), quick 0.6875 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.detection_rate_above_level:
  full: [0.4204, 1.0]
  quick: [0.5833, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.5204 (mean over the evaluation seeds, goal not met), quick 0.7333 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9937 (mean over the evaluation seeds, goal met), quick 0.9947 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.duration_error_s:
  full: [0.0, 0.598]
  quick: [0.0, 0.6235]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.46 (mean over the evaluation seeds, goal not met), quick 0.43 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.05 (mean over the evaluation seeds, goal met), quick 0.045 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.false_alarm_rate:
  full: [0.005, 0.04555]
  quick: [0.005, 0.1695]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.03504 (mean over the evaluation seeds, goal not met), quick 0.1169 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.false_events_per_min:
  full: [0.5, 2.994]
  quick: [0.5, 4.165]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 2.303 (mean over the evaluation seeds, goal not met), quick 2.872 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 4.35]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 1.167 (mean over the evaluation seeds, goal met), quick 3 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.false_events_per_min_holds:
  full: [0.5, 5.417]
  quick: [0.5, 5.438]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 4.167 (mean over the evaluation seeds, goal not met), quick 3.75 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.false_events_per_min_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1.833 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.false_events_per_min_table_no_contact:
  full: [0.5, 3.9]
  quick: [0.5, 4.35]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 3 (mean over the evaluation seeds, goal not met), quick 3 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.flagged_share:
  full: [0.5274, 0.7274]
  quick: [0.7591, 1.0]
  why: "measured, no goal: 0.6274 (full, mean over the evaluation seeds) / 0.9091 (quick); value +- margin"
heldout.mini_arm.momentum.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.85, 1.15]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 0.9662 (mean over the evaluation seeds, goal met), quick 1.014 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.force_ratio_within:
  full: [0.4169, 1.0]
  quick: [0.5643, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.5169 (mean over the evaluation seeds, goal not met), quick 0.7143 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.free_time_in_events_share:
  full: [0.0, 0.2394]
  quick: [0.0, 0.3565]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.1394 (mean over the evaluation seeds, goal not met), quick 0.2065 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.masked_contacts:
  full: [0.0, 20.67]
  quick: [0.0, 7.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 17.67 (mean over the evaluation seeds, goal not met), quick 4 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.nees_moving:
  full: [6.0, 24.0]
  quick: [6.0, 24.0]
  goal: [6.0, 24.0]
  why: "goal [0.5, 2] x nq = 12; full 13.53 (mean over the evaluation seeds, goal met), quick 17.92 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.nees_resting:
  full: [6.0, 24.0]
  quick: [6.0, 24.0]
  goal: [6.0, 24.0]
  why: "goal [0.5, 2] x nq = 12; full 15.78 (mean over the evaluation seeds, goal met), quick 17.17 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 1 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.one_segment_share:
  full: [0.3319, 0.5319]
  quick: [0.3045, 0.6045]
  why: "measured, no goal: 0.4319 (full, mean over the evaluation seeds) / 0.4545 (quick); value +- margin"
heldout.mini_arm.momentum.segment_accuracy:
  full: [0.5504, 1.0]
  quick: [0.5773, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.6504 (mean over the evaluation seeds, goal not met), quick 0.7273 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.set_coverage:
  full: [0.6964, 0.95]
  quick: [0.85, 0.95]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.7964 (mean over the evaluation seeds, goal not met), quick 0.9091 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.momentum.set_width_median:
  full: [0.77, 1.43]
  quick: [0.5775, 1.523]
  why: "measured, no goal: 1.1 (full, mean over the evaluation seeds) / 1.05 (quick); value +- margin"
heldout.mini_arm.momentum.unflagged_over_3x:
  full: [0.0, 0.0]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0 (mean over the evaluation seeds, goal met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nees_moving:
  full: [6.0, 24.0]
  quick: [6.0, 24.0]
  goal: [6.0, 24.0]
  why: "goal [0.5, 2] x nq = 12; full 11.29 (mean over the evaluation seeds, goal met), quick 10.86 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nees_resting:
  full: [6.0, 24.0]
  quick: [6.0, 24.0]
  goal: [6.0, 24.0]
  why: "goal [0.5, 2] x nq = 12; full 10.92 (mean over the evaluation seeds, goal met), quick 10.17 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.above_level_share:
  full: [0.749, 0.949]
  quick: [0.7875, 1.0]
  why: "measured, no goal: 0.849 (full, mean over the evaluation seeds) / 0.9375 (quick); value +- margin"
heldout.mini_arm.nominal.arc_error:
  full: [0.0, 0.1]
  quick: [0.0, 0.432]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.09179 (mean over the evaluation seeds, goal met), quick 0.2979 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.contact_model_error:
  full: [0.0, 0.0]
  quick: [0.06308, 0.1663]
  why: "measured, no goal: 0 (full, mean over the evaluation seeds) / 0.1147 (quick); value +- margin"
heldout.mini_arm.nominal.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.4]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.2133 (mean over the evaluation seeds, goal met), quick 0.24 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.detection_rate:
  full: [0.4626, 1.0]
  quick: [0.4125, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.5626 (mean over the evaluation seeds, goal not met), quick 0.5625 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.detection_rate_above_level:
  full: [0.4594, 1.0]
  quick: [0.45, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.5594 (mean over the evaluation seeds, goal not met), quick 0.6 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9956 (mean over the evaluation seeds, goal met), quick 0.9994 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.duration_error_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.06167 (mean over the evaluation seeds, goal met), quick 0.05 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.06667 (mean over the evaluation seeds, goal met), quick 0.05 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.false_alarm_rate:
  full: [0.005, 0.03859]
  quick: [0.005, 0.1529]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.02968 (mean over the evaluation seeds, goal not met), quick 0.1055 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.false_events_per_min:
  full: [0.5, 2.0]
  quick: [0.5, 3.239]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 1.966 (mean over the evaluation seeds, goal met), quick 2.234 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 1.833 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.false_events_per_min_holds:
  full: [0.5, 3.25]
  quick: [0.5, 3.625]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 2.5 (mean over the evaluation seeds, goal not met), quick 2.5 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.false_events_per_min_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1.5 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.false_events_per_min_table_no_contact:
  full: [0.5, 3.9]
  quick: [0.5, 4.35]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 3 (mean over the evaluation seeds, goal not met), quick 3 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.flagged_share:
  full: [0.4516, 0.6516]
  quick: [0.85, 1.0]
  why: "measured, no goal: 0.5516 (full, mean over the evaluation seeds) / 1 (quick); value +- margin"
heldout.mini_arm.nominal.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.7076, 1.865]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 0.985 (mean over the evaluation seeds, goal met), quick 1.286 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.force_ratio_within:
  full: [0.5363, 1.0]
  quick: [0.2786, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.6363 (mean over the evaluation seeds, goal not met), quick 0.4286 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.free_time_in_events_share:
  full: [0.0, 0.2117]
  quick: [-0.08128, 0.2187]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.1117 (mean over the evaluation seeds, goal not met), quick 0.06872 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.masked_contacts:
  full: [0.0, 17.67]
  quick: [0.0, 8.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 14.67 (mean over the evaluation seeds, goal not met), quick 5 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.nees_moving:
  full: [6.0, 24.0]
  quick: [6.0, 24.0]
  goal: [6.0, 24.0]
  why: "goal [0.5, 2] x nq = 12; full 13.24 (mean over the evaluation seeds, goal met), quick 17.34 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.nees_resting:
  full: [6.0, 24.0]
  quick: [6.0, 24.0]
  goal: [6.0, 24.0]
  why: "goal [0.5, 2] x nq = 12; full 15.65 (mean over the evaluation seeds, goal met), quick 16.99 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [-0.15, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 0.9744 (mean over the evaluation seeds, goal met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.mini_arm.nominal.one_segment_share:
  full: [0.4105, 0.6105]
  quick: [-0.15, 0.15]
  why: "measured, no goal: 0.5105 (full, mean over the evaluation seeds) / 0 (quick); value +- margin"
heldout.mini_arm.nominal.segment_accuracy:
  full: [0.5941, 1.0]
  quick: [0.2944, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.6941 (mean over the evaluation seeds, goal not met), quick 0.4444 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.set_coverage:
  full: [0.7481, 0.95]
  quick: [0.85, 1.0]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.8481 (mean over the evaluation seeds, goal not met), quick 1 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.nominal.set_width_median:
  full: [0.3967, 0.7367]
  quick: [1.21, 3.19]
  why: "measured, no goal: 0.5667 (full, mean over the evaluation seeds) / 2.2 (quick); value +- margin"
heldout.mini_arm.nominal.unflagged_over_3x:
  full: [0.0, 0.0]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0 (mean over the evaluation seeds, goal met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 0.9744 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.one_segment_share:
  full: [0.4105, 0.6105]
  quick: [-0.03889, 0.2611]
  why: "measured, no goal: 0.5105 (full, mean over the evaluation seeds) / 0.1111 (quick); value +- margin"
heldout.mini_arm.realtime_factor:
  full: [10.0, .inf]
  quick: [10.0, .inf]
  goal: [10.0, .inf]
  why: "goal >= 10x real time per CPU second; full 16.56 (mean over the evaluation seeds, goal met), quick 17.64 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.segment_accuracy:
  full: [0.5941, 1.0]
  quick: [0.2944, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.6941 (mean over the evaluation seeds, goal not met), quick 0.4444 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.set_coverage:
  full: [0.85, 0.95]
  quick: [0.85, 0.95]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.8871 (mean over the evaluation seeds, goal met), quick 0.8889 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.mini_arm.set_width_median:
  full: [0.3908, 0.7258]
  quick: [0.7975, 2.102]
  why: "measured, no goal: 0.5583 (full, mean over the evaluation seeds) / 1.45 (quick); value +- margin"
heldout.mini_arm.unflagged_over_3x:
  full: [0.0, 0.0]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0 (mean over the evaluation seeds, goal met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.above_level_share:
  full: [0.5998, 0.7998]
  quick: [0.6, 0.9]
  why: "measured, no goal: 0.6998 (full, mean over the evaluation seeds) / 0.75 (quick); value +- margin"
heldout.paper_arm.arc_error:
  full: [0.0, 0.1]
  quick: [0.0, 0.1]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.09007 (mean over the evaluation seeds, goal met), quick 0.0837 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.contact_model_error:
  full: [0.006061, 0.01126]
  quick: [0.01422, 0.0375]
  why: "measured, no goal: 0.008658 (full, mean over the evaluation seeds) / 0.02586 (quick); value +- margin"
heldout.paper_arm.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.58]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.28 (mean over the evaluation seeds, goal met), quick 0.4 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.detection_rate:
  full: [0.6847, 1.0]
  quick: [0.6, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.7847 (mean over the evaluation seeds, goal not met), quick 0.75 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.detection_rate_above_level:
  full: [0.8005, 1.0]
  quick: [0.6833, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.9005 (mean over the evaluation seeds, goal not met), quick 0.8333 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9972 (mean over the evaluation seeds, goal met), quick 0.9897 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.duration_error_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.06833 (mean over the evaluation seeds, goal met), quick 0.255 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.14 (mean over the evaluation seeds, goal met), quick 0.15 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.false_alarm_rate:
  full: [0.005, 0.03923]
  quick: [0.005, 0.03659]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.03018 (mean over the evaluation seeds, goal not met), quick 0.02524 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.false_events_per_min:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 0.9551 (mean over the evaluation seeds, goal met), quick 0.9574 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 1.167 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.false_events_per_min_holds:
  full: [0.05, 2.0]
  quick: [0.0, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 0.2083 (mean over the evaluation seeds, goal not met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.paper_arm.false_events_per_min_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1.333 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.false_events_per_min_table_no_contact:
  full: [0.5, 2.0]
  quick: [0.0, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1 (mean over the evaluation seeds, goal met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.paper_arm.flagged_share:
  full: [0.5688, 0.7688]
  quick: [0.85, 1.0]
  why: "measured, no goal: 0.6688 (full, mean over the evaluation seeds) / 1 (quick); value +- margin"
heldout.paper_arm.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.85, 1.15]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 0.9993 (mean over the evaluation seeds, goal met), quick 1.013 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.force_ratio_within:
  full: [0.5598, 1.0]
  quick: [0.5167, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.6598 (mean over the evaluation seeds, goal not met), quick 0.6667 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.free_time_in_events_share:
  full: [0.0, 0.05]
  quick: [-0.02317, 0.2768]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.01617 (mean over the evaluation seeds, goal met), quick 0.1268 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.gp_coverage:
  full: [7.207, 10.81]
  quick: [6.069, 11.27]
  why: "measured, no goal: 9.009 (full, mean over the evaluation seeds) / 8.67 (quick); value +- margin"
heldout.paper_arm.gp_coverage_rich:
  full: [0.05786, 0.08679]
  quick: [0.1972, 0.3662]
  why: "measured, no goal: 0.07232 (full, mean over the evaluation seeds) / 0.2817 (quick); value +- margin"
heldout.paper_arm.gp_error_insample_reduction:
  full: [4.536, .inf]
  quick: [3.969, .inf]
  goal: [10.0, .inf]
  why: "goal in-sample reduction >= 10x; full 5.67 (mean over the evaluation seeds, goal not met), quick 5.67 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.gp_error_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  goal: [0.0, 1.1]
  why: "goal <= 1.1 with the paper's 9 holds (a guard: 1 while the gate is closed); full 1 (mean over the evaluation seeds, goal met), quick 0.9999 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.gp_error_ratio_rich:
  full: [0.0, 0.5]
  quick: [0.0, 0.8981]
  goal: [0.0, 0.5]
  why: "goal <= 0.5 after the richer training protocol; full 0.4111 (mean over the evaluation seeds, goal met), quick 0.6909 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.gp_error_with:
  full: [0.06638, 0.09956]
  quick: [0.04825, 0.0896]
  why: "measured, no goal: 0.08297 (full, mean over the evaluation seeds) / 0.06893 (quick); value +- margin"
heldout.paper_arm.gp_error_without:
  full: [0.06636, 0.09954]
  quick: [0.04825, 0.08962]
  why: "measured, no goal: 0.08295 (full, mean over the evaluation seeds) / 0.06894 (quick); value +- margin"
heldout.paper_arm.gp_error_worst_hold_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  goal: [0.0, 1.1]
  why: "goal <= 1.1 at every held-out posture; full 1.002 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.gp_error_worst_hold_ratio_rich:
  full: [0.0, 1.556]
  quick: [0.0, 1.797]
  goal: [0.0, 1.1]
  why: "goal no held-out posture above 1.1; full 1.297 (mean over the evaluation seeds, goal not met), quick 1.382 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.gp_gate_open_fraction:
  full: [0.0, 0.02]
  quick: [0.0, 0.02]
  why: "measured, no goal: 0 (full, mean over the evaluation seeds) / 0 (quick); value +- margin"
heldout.paper_arm.gp_gate_open_fraction_rich:
  full: [0.8975, 1.0]
  quick: [0.8264, 1.0]
  why: "measured, no goal: 0.9972 (full, mean over the evaluation seeds) / 0.9722 (quick); value +- margin"
heldout.paper_arm.masked_contacts:
  full: [0.0, 6.0]
  quick: [0.0, 5.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 3 (mean over the evaluation seeds, goal not met), quick 2 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.above_level_share:
  full: [0.6308, 0.8308]
  quick: [0.6, 0.9]
  why: "measured, no goal: 0.7308 (full, mean over the evaluation seeds) / 0.75 (quick); value +- margin"
heldout.paper_arm.momentum.arc_error:
  full: [0.0, 0.1]
  quick: [0.0, 0.1896]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.08997 (mean over the evaluation seeds, goal met), quick 0.1308 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.contact_model_error:
  full: [0.02139, 0.03972]
  quick: [0.02636, 0.0695]
  why: "measured, no goal: 0.03055 (full, mean over the evaluation seeds) / 0.04793 (quick); value +- margin"
heldout.paper_arm.momentum.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.4]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.185 (mean over the evaluation seeds, goal met), quick 0.19 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.detection_rate:
  full: [0.7073, 1.0]
  quick: [0.725, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.8073 (mean over the evaluation seeds, goal not met), quick 0.875 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.detection_rate_above_level:
  full: [0.95, 1.0]
  quick: [0.7667, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.9608 (mean over the evaluation seeds, goal met), quick 0.9167 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9985 (mean over the evaluation seeds, goal met), quick 0.9957 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.duration_error_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.7323]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.065 (mean over the evaluation seeds, goal met), quick 0.505 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.04667 (mean over the evaluation seeds, goal met), quick 0.05 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.false_alarm_rate:
  full: [0.0005, 0.02]
  quick: [0.0, 0.02]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.001845 (mean over the evaluation seeds, goal not met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.paper_arm.momentum.false_events_per_min:
  full: [0.5, 2.0]
  quick: [0.5, 3.702]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 1.798 (mean over the evaluation seeds, goal met), quick 2.553 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 1.5 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.false_events_per_min_holds:
  full: [0.5, 3.25]
  quick: [0.5, 7.25]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 2.5 (mean over the evaluation seeds, goal not met), quick 5 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.false_events_per_min_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1.667 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.false_events_per_min_table_no_contact:
  full: [0.5, 2.0]
  quick: [0.0, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1 (mean over the evaluation seeds, goal met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.paper_arm.momentum.flagged_share:
  full: [0.8696, 1.0]
  quick: [0.85, 1.0]
  why: "measured, no goal: 0.9696 (full, mean over the evaluation seeds) / 1 (quick); value +- margin"
heldout.paper_arm.momentum.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.85, 1.15]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 1.007 (mean over the evaluation seeds, goal met), quick 1.012 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.force_ratio_within:
  full: [0.5384, 1.0]
  quick: [0.4333, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.6384 (mean over the evaluation seeds, goal not met), quick 0.5833 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.free_time_in_events_share:
  full: [-0.04264, 0.1574]
  quick: [0.0, 0.05]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.05736 (mean over the evaluation seeds, goal not met), quick 0.04397 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.masked_contacts:
  full: [0.0, 4.0]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 1 (mean over the evaluation seeds, goal not met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.nees_moving:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  goal: [4.5, 18.0]
  why: "goal [0.5, 2] x nq = 9; full 7.374 (mean over the evaluation seeds, goal met), quick 6.362 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.nees_resting:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  goal: [4.5, 18.0]
  why: "goal [0.5, 2] x nq = 9; full 10.32 (mean over the evaluation seeds, goal met), quick 7.95 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 0.9251 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.one_segment_share:
  full: [0.3658, 0.5658]
  quick: [0.2786, 0.5786]
  why: "measured, no goal: 0.4658 (full, mean over the evaluation seeds) / 0.4286 (quick); value +- margin"
heldout.paper_arm.momentum.segment_accuracy:
  full: [0.7056, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.8056 (mean over the evaluation seeds, goal not met), quick 0.9286 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.set_coverage:
  full: [0.85, 0.95]
  quick: [0.6357, 0.95]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.8511 (mean over the evaluation seeds, goal met), quick 0.7857 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.momentum.set_width_median:
  full: [0.315, 0.585]
  quick: [0.3231, 0.8519]
  why: "measured, no goal: 0.45 (full, mean over the evaluation seeds) / 0.5875 (quick); value +- margin"
heldout.paper_arm.momentum.unflagged_over_3x:
  full: [0.0, 0.0]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0 (mean over the evaluation seeds, goal met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nees_moving:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  goal: [4.5, 18.0]
  why: "goal [0.5, 2] x nq = 9; full 9.422 (mean over the evaluation seeds, goal met), quick 8.544 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nees_resting:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  goal: [4.5, 18.0]
  why: "goal [0.5, 2] x nq = 9; full 8.288 (mean over the evaluation seeds, goal met), quick 12.3 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.above_level_share:
  full: [0.5998, 0.7998]
  quick: [0.6, 0.9]
  why: "measured, no goal: 0.6998 (full, mean over the evaluation seeds) / 0.75 (quick); value +- margin"
heldout.paper_arm.nominal.arc_error:
  full: [0.0, 0.1]
  quick: [0.0, 0.1]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.09695 (mean over the evaluation seeds, goal met), quick 0.05544 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.contact_model_error:
  full: [0.005444, 0.01011]
  quick: [0.01402, 0.03695]
  why: "measured, no goal: 0.007777 (full, mean over the evaluation seeds) / 0.02548 (quick); value +- margin"
heldout.paper_arm.nominal.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.58]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.28 (mean over the evaluation seeds, goal met), quick 0.4 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.detection_rate:
  full: [0.6847, 1.0]
  quick: [0.6, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.7847 (mean over the evaluation seeds, goal not met), quick 0.75 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.detection_rate_above_level:
  full: [0.8005, 1.0]
  quick: [0.6833, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.9005 (mean over the evaluation seeds, goal not met), quick 0.8333 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9975 (mean over the evaluation seeds, goal met), quick 0.9942 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.duration_error_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.07333 (mean over the evaluation seeds, goal met), quick 0.23 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.1417 (mean over the evaluation seeds, goal met), quick 0.15 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.false_alarm_rate:
  full: [0.0005, 0.02]
  quick: [0.0, 0.02]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.001448 (mean over the evaluation seeds, goal not met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.paper_arm.nominal.false_events_per_min:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 0.9551 (mean over the evaluation seeds, goal met), quick 0.9574 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 1.167 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.false_events_per_min_holds:
  full: [0.05, 2.0]
  quick: [0.0, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 0.2083 (mean over the evaluation seeds, goal not met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.paper_arm.nominal.false_events_per_min_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1.333 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.false_events_per_min_table_no_contact:
  full: [0.5, 2.0]
  quick: [0.0, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1 (mean over the evaluation seeds, goal met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.paper_arm.nominal.flagged_share:
  full: [0.5394, 0.7394]
  quick: [0.85, 1.0]
  why: "measured, no goal: 0.6394 (full, mean over the evaluation seeds) / 1 (quick); value +- margin"
heldout.paper_arm.nominal.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.85, 1.15]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 1.001 (mean over the evaluation seeds, goal met), quick 1.005 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.force_ratio_within:
  full: [0.5585, 1.0]
  quick: [0.6278, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.6585 (mean over the evaluation seeds, goal not met), quick 0.7778 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.free_time_in_events_share:
  full: [0.0, 0.05]
  quick: [-0.02288, 0.2771]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.01616 (mean over the evaluation seeds, goal met), quick 0.1271 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.masked_contacts:
  full: [0.0, 6.0]
  quick: [0.0, 5.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 3 (mean over the evaluation seeds, goal not met), quick 2 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.nees_moving:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  goal: [4.5, 18.0]
  why: "goal [0.5, 2] x nq = 9; full 7.319 (mean over the evaluation seeds, goal met), quick 6.448 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.nees_resting:
  full: [4.5, 18.0]
  quick: [4.5, 18.0]
  goal: [4.5, 18.0]
  why: "goal [0.5, 2] x nq = 9; full 10.24 (mean over the evaluation seeds, goal met), quick 8.059 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 0.949 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.one_segment_share:
  full: [0.4161, 0.6161]
  quick: [0.1833, 0.4833]
  why: "measured, no goal: 0.5161 (full, mean over the evaluation seeds) / 0.3333 (quick); value +- margin"
heldout.paper_arm.nominal.segment_accuracy:
  full: [0.6729, 1.0]
  quick: [0.6833, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.7729 (mean over the evaluation seeds, goal not met), quick 0.8333 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.set_coverage:
  full: [0.7024, 0.95]
  quick: [0.85, 0.95]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.8024 (mean over the evaluation seeds, goal not met), quick 0.9167 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.nominal.set_width_median:
  full: [0.35, 0.65]
  quick: [0.2613, 0.6888]
  why: "measured, no goal: 0.5 (full, mean over the evaluation seeds) / 0.475 (quick); value +- margin"
heldout.paper_arm.nominal.unflagged_over_3x:
  full: [0.0, 3.333]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0.3333 (mean over the evaluation seeds, goal not met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 1 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.one_segment_share:
  full: [0.3879, 0.5879]
  quick: [0.1833, 0.4833]
  why: "measured, no goal: 0.4879 (full, mean over the evaluation seeds) / 0.3333 (quick); value +- margin"
heldout.paper_arm.realtime_factor:
  full: [10.0, .inf]
  quick: [10.0, .inf]
  goal: [10.0, .inf]
  why: "goal >= 10x real time per CPU second; full 18.64 (mean over the evaluation seeds, goal met), quick 22.02 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.segment_accuracy:
  full: [0.711, 1.0]
  quick: [0.5167, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.811 (mean over the evaluation seeds, goal not met), quick 0.6667 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.set_coverage:
  full: [0.85, 0.95]
  quick: [0.85, 0.95]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.8625 (mean over the evaluation seeds, goal met), quick 0.9167 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.paper_arm.set_width_median:
  full: [0.42, 0.78]
  quick: [0.2613, 0.6888]
  why: "measured, no goal: 0.6 (full, mean over the evaluation seeds) / 0.475 (quick); value +- margin"
heldout.paper_arm.unflagged_over_3x:
  full: [0.0, 3.333]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0.3333 (mean over the evaluation seeds, goal not met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.above_level_share:
  full: [0.5977, 0.7977]
  quick: [0.45, 0.75]
  why: "measured, no goal: 0.6977 (full, mean over the evaluation seeds) / 0.6 (quick); value +- margin"
heldout.soft_arm.arc_error:
  full: [0.0, 0.1]
  quick: [0.0, 0.1]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.04351 (mean over the evaluation seeds, goal met), quick 0.06033 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.contact_model_error:
  full: [0.00319, 0.005925]
  quick: [0.00378, 0.009965]
  why: "measured, no goal: 0.004558 (full, mean over the evaluation seeds) / 0.006872 (quick); value +- margin"
heldout.soft_arm.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.4]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.2533 (mean over the evaluation seeds, goal met), quick 0.26 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.detection_rate:
  full: [0.5279, 1.0]
  quick: [0.25, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.6279 (mean over the evaluation seeds, goal not met), quick 0.4 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.detection_rate_above_level:
  full: [0.642, 1.0]
  quick: [0.4056, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.742 (mean over the evaluation seeds, goal not met), quick 0.5556 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9931 (mean over the evaluation seeds, goal met), quick 0.9958 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.duration_error_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.07167 (mean over the evaluation seeds, goal met), quick 0.075 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.05 (mean over the evaluation seeds, goal met), quick 0.05 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.false_alarm_rate:
  full: [0.005, 0.03838]
  quick: [0.005, 0.02]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.02952 (mean over the evaluation seeds, goal not met), quick 0.01047 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.false_events_per_min:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 1.629 (mean over the evaluation seeds, goal met), quick 1.915 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 0.8333 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.false_events_per_min_holds:
  full: [0.5, 2.0]
  quick: [0.5, 3.625]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1.875 (mean over the evaluation seeds, goal met), quick 2.5 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.false_events_per_min_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 2 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.false_events_per_min_table_no_contact:
  full: [0.5, 3.9]
  quick: [0.5, 4.35]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 3 (mean over the evaluation seeds, goal not met), quick 3 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.flagged_share:
  full: [0.2103, 0.4103]
  quick: [0.1833, 0.4833]
  why: "measured, no goal: 0.3103 (full, mean over the evaluation seeds) / 0.3333 (quick); value +- margin"
heldout.soft_arm.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.85, 1.15]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 0.9534 (mean over the evaluation seeds, goal met), quick 1.008 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.force_ratio_within:
  full: [0.6857, 1.0]
  quick: [0.8, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.7857 (mean over the evaluation seeds, goal not met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.free_time_in_events_share:
  full: [0.0, 0.2954]
  quick: [0.0, 0.5389]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.1954 (mean over the evaluation seeds, goal not met), quick 0.3889 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.gp_coverage:
  full: [15.98, 23.97]
  quick: [19.59, 36.38]
  why: "measured, no goal: 19.98 (full, mean over the evaluation seeds) / 27.98 (quick); value +- margin"
heldout.soft_arm.gp_coverage_rich:
  full: [0.06682, 0.1002]
  quick: [0.1991, 0.3697]
  why: "measured, no goal: 0.08352 (full, mean over the evaluation seeds) / 0.2844 (quick); value +- margin"
heldout.soft_arm.gp_error_insample_reduction:
  full: [4.969, .inf]
  quick: [4.348, .inf]
  goal: [10.0, .inf]
  why: "goal in-sample reduction >= 10x; full 6.211 (mean over the evaluation seeds, goal not met), quick 6.211 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.gp_error_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  goal: [0.0, 1.1]
  why: "goal <= 1.1 with the paper's 9 holds (a guard: 1 while the gate is closed); full 1 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.gp_error_ratio_rich:
  full: [0.0, 0.5]
  quick: [0.0, 1.66]
  goal: [0.0, 0.5]
  why: "goal <= 0.5 after the richer training protocol; full 0.3011 (mean over the evaluation seeds, goal met), quick 1.277 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.gp_error_with:
  full: [0.03468, 0.05202]
  quick: [0.01232, 0.02287]
  why: "measured, no goal: 0.04335 (full, mean over the evaluation seeds) / 0.0176 (quick); value +- margin"
heldout.soft_arm.gp_error_without:
  full: [0.03468, 0.05202]
  quick: [0.01232, 0.02287]
  why: "measured, no goal: 0.04335 (full, mean over the evaluation seeds) / 0.0176 (quick); value +- margin"
heldout.soft_arm.gp_error_worst_hold_ratio:
  full: [0.0, 1.1]
  quick: [0.0, 1.1]
  goal: [0.0, 1.1]
  why: "goal <= 1.1 at every held-out posture; full 1 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.gp_error_worst_hold_ratio_rich:
  full: [0.0, 1.1]
  quick: [0.0, 3.908]
  goal: [0.0, 1.1]
  why: "goal no held-out posture above 1.1; full 0.9494 (mean over the evaluation seeds, goal met), quick 3.006 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.gp_gate_open_fraction:
  full: [0.0, 0.02]
  quick: [0.0, 0.02]
  why: "measured, no goal: 0 (full, mean over the evaluation seeds) / 0 (quick); value +- margin"
heldout.soft_arm.gp_gate_open_fraction_rich:
  full: [0.8998, 1.0]
  quick: [0.85, 1.0]
  why: "measured, no goal: 0.9997 (full, mean over the evaluation seeds) / 1 (quick); value +- margin"
heldout.soft_arm.masked_contacts:
  full: [0.0, 12.67]
  quick: [0.0, 9.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 9.667 (mean over the evaluation seeds, goal not met), quick 6 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.above_level_share:
  full: [0.7295, 0.9295]
  quick: [0.7167, 1.0]
  why: "measured, no goal: 0.8295 (full, mean over the evaluation seeds) / 0.8667 (quick); value +- margin"
heldout.soft_arm.momentum.arc_error:
  full: [0.0, 0.1]
  quick: [0.0, 0.1]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.05402 (mean over the evaluation seeds, goal met), quick 0.05437 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.contact_model_error:
  full: [0.007362, 0.01367]
  quick: [0.003171, 0.00836]
  why: "measured, no goal: 0.01052 (full, mean over the evaluation seeds) / 0.005765 (quick); value +- margin"
heldout.soft_arm.momentum.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.4]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.19 (mean over the evaluation seeds, goal met), quick 0.185 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.detection_rate:
  full: [0.6984, 1.0]
  quick: [0.65, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.7984 (mean over the evaluation seeds, goal not met), quick 0.8 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.detection_rate_above_level:
  full: [0.7884, 1.0]
  quick: [0.7731, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.8884 (mean over the evaluation seeds, goal not met), quick 0.9231 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9921 (mean over the evaluation seeds, goal met), quick 0.9883 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.duration_error_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.05667 (mean over the evaluation seeds, goal met), quick 0.16 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.05 (mean over the evaluation seeds, goal met), quick 0.05 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.false_alarm_rate:
  full: [0.005, 0.02987]
  quick: [0.005, 0.04315]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.02297 (mean over the evaluation seeds, goal not met), quick 0.02976 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.false_events_per_min:
  full: [0.5, 3.067]
  quick: [0.5, 3.239]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 2.36 (mean over the evaluation seeds, goal not met), quick 2.234 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 1.5 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.false_events_per_min_holds:
  full: [0.5, 5.417]
  quick: [0.5, 9.062]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 4.167 (mean over the evaluation seeds, goal not met), quick 6.25 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.false_events_per_min_motion:
  full: [0.5, 2.817]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 2.167 (mean over the evaluation seeds, goal not met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.false_events_per_min_table_no_contact:
  full: [0.0, 2.0]
  quick: [0.0, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 0 (mean over the evaluation seeds, goal not met), quick 0 (goal not met); where not met the band is the hull of the goal and the value -+ margin; measured 0 in the full and quick run (no contact-free sample above ON: a conservative covariance), so its band starts at 0; a detector that never fires fails detection_rate's band instead"
heldout.soft_arm.momentum.flagged_share:
  full: [0.3198, 0.5198]
  quick: [0.2667, 0.5667]
  why: "measured, no goal: 0.4198 (full, mean over the evaluation seeds) / 0.4167 (quick); value +- margin"
heldout.soft_arm.momentum.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.85, 1.15]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 0.9575 (mean over the evaluation seeds, goal met), quick 0.9444 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.force_ratio_within:
  full: [0.6046, 1.0]
  quick: [0.8, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.7046 (mean over the evaluation seeds, goal not met), quick 0.8333 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.free_time_in_events_share:
  full: [-0.02707, 0.1729]
  quick: [-0.07166, 0.2283]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.07293 (mean over the evaluation seeds, goal not met), quick 0.07834 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.masked_contacts:
  full: [0.0, 7.0]
  quick: [0.0, 4.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 4 (mean over the evaluation seeds, goal not met), quick 1 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.nees_moving:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  goal: [3.0, 12.0]
  why: "goal [0.5, 2] x nq = 6; full 5.941 (mean over the evaluation seeds, goal met), quick 5.013 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.nees_resting:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  goal: [3.0, 12.0]
  why: "goal [0.5, 2] x nq = 6; full 7.149 (mean over the evaluation seeds, goal met), quick 9.186 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 0.9656 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.one_segment_share:
  full: [0.4892, 0.6892]
  quick: [0.4333, 0.7333]
  why: "measured, no goal: 0.5892 (full, mean over the evaluation seeds) / 0.5833 (quick); value +- margin"
heldout.soft_arm.momentum.segment_accuracy:
  full: [0.7293, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.8293 (mean over the evaluation seeds, goal not met), quick 0.9167 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.set_coverage:
  full: [0.85, 0.95]
  quick: [0.85, 0.95]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.8568 (mean over the evaluation seeds, goal met), quick 0.9167 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.momentum.set_width_median:
  full: [0.1167, 0.2167]
  quick: [0.09625, 0.2537]
  why: "measured, no goal: 0.1667 (full, mean over the evaluation seeds) / 0.175 (quick); value +- margin"
heldout.soft_arm.momentum.unflagged_over_3x:
  full: [0.0, 3.333]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0.3333 (mean over the evaluation seeds, goal not met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nees_moving:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  goal: [3.0, 12.0]
  why: "goal [0.5, 2] x nq = 6; full 5.057 (mean over the evaluation seeds, goal met), quick 4.217 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nees_resting:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  goal: [3.0, 12.0]
  why: "goal [0.5, 2] x nq = 6; full 5.572 (mean over the evaluation seeds, goal met), quick 5.426 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.above_level_share:
  full: [0.5977, 0.7977]
  quick: [0.45, 0.75]
  why: "measured, no goal: 0.6977 (full, mean over the evaluation seeds) / 0.6 (quick); value +- margin"
heldout.soft_arm.nominal.arc_error:
  full: [0.0, 0.1]
  quick: [0.0, 0.1]
  goal: [0.0, 0.1]
  why: "goal median arc error <= 0.1 segment lengths; full 0.0436 (mean over the evaluation seeds, goal met), quick 0.05962 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.contact_model_error:
  full: [0.003191, 0.005925]
  quick: [0.003319, 0.00875]
  why: "measured, no goal: 0.004558 (full, mean over the evaluation seeds) / 0.006034 (quick); value +- margin"
heldout.soft_arm.nominal.delay_s:
  full: [0.0, 0.4]
  quick: [0.0, 0.4]
  goal: [0.0, 0.4]
  why: "goal median delay <= 0.4 s; full 0.2533 (mean over the evaluation seeds, goal met), quick 0.26 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.detection_rate:
  full: [0.5357, 1.0]
  quick: [0.25, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.6357 (mean over the evaluation seeds, goal not met), quick 0.4 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.detection_rate_above_level:
  full: [0.6543, 1.0]
  quick: [0.4056, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95 over the contacts above the sensitivity map's level; full 0.7543 (mean over the evaluation seeds, goal not met), quick 0.5556 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.direction_cosine_median:
  full: [0.95, 1.0]
  quick: [0.95, 1.0]
  goal: [0.95, 1.0]
  why: "goal >= 0.95; full 0.9934 (mean over the evaluation seeds, goal met), quick 0.9961 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.duration_error_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal median |t_end - t_off| <= 0.3 s; full 0.07 (mean over the evaluation seeds, goal met), quick 0.075 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.end_latency_s:
  full: [0.0, 0.3]
  quick: [0.0, 0.3]
  goal: [0.0, 0.3]
  why: "goal the release decided within 0.3 s of the end it dates; full 0.05 (mean over the evaluation seeds, goal met), quick 0.05 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.false_alarm_rate:
  full: [0.005, 0.02]
  quick: [0.005, 0.02934]
  goal: [0.005, 0.02]
  why: "goal within [0.5 %, 2 %] for the nominal 1 %; full 0.01728 (mean over the evaluation seeds, goal met), quick 0.02024 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.false_events_per_min:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the --false_event_rate set (1 per minute); full 1.629 (mean over the evaluation seeds, goal met), quick 1.915 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.false_events_per_min_fast_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set, on motion twice as fast; full 0.8333 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.false_events_per_min_holds:
  full: [0.5, 2.0]
  quick: [0.5, 3.625]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 1.875 (mean over the evaluation seeds, goal met), quick 2.5 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.false_events_per_min_motion:
  full: [0.5, 2.0]
  quick: [0.5, 2.0]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 2 (mean over the evaluation seeds, goal met), quick 2 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.false_events_per_min_table_no_contact:
  full: [0.5, 3.9]
  quick: [0.5, 4.35]
  goal: [0.5, 2.0]
  why: "goal within a factor 2 of the rate set (1 per minute); full 3 (mean over the evaluation seeds, goal not met), quick 3 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.flagged_share:
  full: [0.2183, 0.4183]
  quick: [0.1833, 0.4833]
  why: "measured, no goal: 0.3183 (full, mean over the evaluation seeds) / 0.3333 (quick); value +- margin"
heldout.soft_arm.nominal.force_ratio_median:
  full: [0.85, 1.15]
  quick: [0.85, 1.15]
  goal: [0.85, 1.15]
  why: "goal within [0.85, 1.15]; full 0.9538 (mean over the evaluation seeds, goal met), quick 1.01 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.force_ratio_within:
  full: [0.689, 1.0]
  quick: [0.8, 1.0]
  goal: [0.8, 1.0]
  why: "goal >= 80 % of the pushes with a force ratio in [0.67, 1.5]; full 0.789 (mean over the evaluation seeds, goal not met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.free_time_in_events_share:
  full: [0.0, 0.289]
  quick: [0.0, 0.5389]
  goal: [0.0, 0.05]
  why: "goal <= 5 % of the contact-free time inside an event; full 0.189 (mean over the evaluation seeds, goal not met), quick 0.3889 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.masked_contacts:
  full: [0.0, 12.33]
  quick: [0.0, 9.0]
  goal: [0.0, 0.0]
  why: "goal no masked contact; full 9.333 (mean over the evaluation seeds, goal not met), quick 6 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.nees_moving:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  goal: [3.0, 12.0]
  why: "goal [0.5, 2] x nq = 6; full 5.344 (mean over the evaluation seeds, goal met), quick 4.146 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.nees_resting:
  full: [3.0, 12.0]
  quick: [3.0, 12.0]
  goal: [3.0, 12.0]
  why: "goal [0.5, 2] x nq = 6; full 7.099 (mean over the evaluation seeds, goal met), quick 8.147 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 1 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.one_segment_share:
  full: [0.5817, 0.7817]
  quick: [0.5167, 0.8167]
  why: "measured, no goal: 0.6817 (full, mean over the evaluation seeds) / 0.6667 (quick); value +- margin"
heldout.soft_arm.nominal.segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.9145 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.set_coverage:
  full: [0.85, 0.95]
  quick: [0.85, 1.0]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.9268 (mean over the evaluation seeds, goal met), quick 1 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.nominal.set_width_median:
  full: [0.1021, 0.1896]
  quick: [0.1169, 0.3081]
  why: "measured, no goal: 0.1458 (full, mean over the evaluation seeds) / 0.2125 (quick); value +- margin"
heldout.soft_arm.nominal.unflagged_over_3x:
  full: [0.0, 0.0]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0 (mean over the evaluation seeds, goal met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.one_segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9 over the pushes whose credible set lies in one segment; full 1 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.one_segment_share:
  full: [0.5897, 0.7897]
  quick: [0.5167, 0.8167]
  why: "measured, no goal: 0.6897 (full, mean over the evaluation seeds) / 0.6667 (quick); value +- margin"
heldout.soft_arm.realtime_factor:
  full: [10.0, .inf]
  quick: [10.0, .inf]
  goal: [10.0, .inf]
  why: "goal >= 10x real time per CPU second; full 37.84 (mean over the evaluation seeds, goal met), quick 42.29 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.segment_accuracy:
  full: [0.9, 1.0]
  quick: [0.9, 1.0]
  goal: [0.9, 1.0]
  why: "goal >= 0.9; full 0.913 (mean over the evaluation seeds, goal met), quick 1 (goal met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.set_coverage:
  full: [0.85, 0.95]
  quick: [0.85, 1.0]
  goal: [0.85, 0.95]
  why: "goal the true point in the 90 % credible set for 85-95 % of pushes; full 0.9245 (mean over the evaluation seeds, goal met), quick 1 (goal not met); where not met the band is the hull of the goal and the value -+ margin"
heldout.soft_arm.set_width_median:
  full: [0.1021, 0.1896]
  quick: [0.1169, 0.3081]
  why: "measured, no goal: 0.1458 (full, mean over the evaluation seeds) / 0.2125 (quick); value +- margin"
heldout.soft_arm.unflagged_over_3x:
  full: [0.0, 0.0]
  quick: [0.0, 0.0]
  goal: [0.0, 0.0]
  why: "goal no force above 3x the true one on an event not flagged ambiguous; full 0 (mean over the evaluation seeds, goal met), quick 0 (goal met); where not met the band is the hull of the goal and the value -+ margin"
