# Pass bands of softdob_reproduce's claims (issue 16). softdob_reproduce exits 1 when a claim
# is outside the band of its run's kind (`full`, or `quick` for --quick; NaN is outside),
# has no entry here, or, in a run of all groups, an entry names an id the run did not
# produce; 2 when this file is malformed. One exact claim id per entry:
#   ID:
#     full: [lo, hi]     # inclusive; .inf / -.inf for an open side (not both)
#     quick: [lo, hi]
#     why: "where the band comes from"   (one line)
# A band is the goal where the code meets it (a detection rate of 1, the chi-square band of
# a NEES mean, Theorem 3's ratio 1). Otherwise it is the value measured with this code and
# seed 1 plus a margin, and `why` says "measured": for a value the seeds fix (every claim here
# is deterministic for a seed) a few % for round-off, compiler and platform (CVODE's adaptive
# steps, Ceres, the GP's hyperparameter search); wider where a small count or a posture-level
# bias makes the value jump under a small change. Bands hold for seed 1; another --seed may
# leave the measured ones. Measured by `softdob_reproduce --out=/tmp/rep_full` and `--quick`.

# --- detect (claims_detect.cc): detection, NEES, localisation on the PCC twin -----------
detect.false_alarm_rate:
  full: [0.001, 0.02]
  quick: [0, 0.03]
  why: "nominal alpha = 1 %; measured 0.41 % (full, 30 postures) / 0 (quick, 6): the error is a bias per posture, so the rate moves by a factor ~2 between posture sets (README of benchmarks/reproduce) and is all-or-nothing over 6; band full 1/10 .. 2x nominal, quick <= 3x nominal (a covariance a few times too small gives more)"
detect.false_events_per_min:
  full: [0, 2]
  quick: [0, 2]
  why: "measured 0.67 (full: 4 events in 360 s) / 0 (quick, 72 s); bound 2 per minute, 3 Poisson sd above the full count (10 events), at most 2 events in the quick run"
detect.nees_mean.contact_free:
  full: [7.667, 10.44]
  quick: [6.135, 12.41]
  why: "goal: the 95 % band of the mean of n independent chi2(9) values, chi2(9n)/n quantiles, n = 36 (full) / 7 (quick) samples; met (8.44 / 7.54)"
detect.nees_mean.constant_force:
  full: [6.761, 11.56]
  quick: [5.931, 12.70]
  why: "goal: the chi2(9n)/n 95 % band, n = 12 (full) / 6 (quick); met (8.82 / 7.42)"
detect.delay_s:
  full: [0.2, 0.45]
  quick: [0.2, 0.4]
  why: "lower: the detector's 0.2 s minimum duration after the first exceedance (faster means the event logic broke); upper: measured median 0.355 s (full, 36 pushes) / 0.28 s (quick, 12) + 27 % / + 43 %"
detect.pole_detection_rate:
  full: [1, 1]
  quick: [1, 1]
  why: "paper: 100 %; met (36/36, 12/12 pushes overlapped by an event)"
localise.segment_accuracy:
  full: [0.9, 1]
  quick: [0.9, 1]
  why: "issue 8 aims >= 0.95, NOT met since the pushes are localised at the detector's own event peaks: measured 34/36 = 0.944 (full) / 11/12 = 0.917 (quick); the band allows one more miss in the full run (33/36) and none in the quick one"
localise.arc_error:
  full: [-.inf, 0.12]
  quick: [-.inf, 0.25]
  why: "measured median 0.078 (full, 36 pushes) / 0.159 (quick, 12) segment lengths + 50 %: segment-1 pushes are ambiguous along s (start points at |s - 0.5| = 0.3), so the median of 12 jumps; a wrong segment costs >= 0.5"
localise.force_ratio:
  full: [0.93, 1.03]
  quick: [0.93, 1.03]
  why: "a first-order observer's magnitude, ~1; measured 0.978 (full, 10 unambiguous pushes) / 0.976 (quick, 6), band measured +- 5 %"

# --- observers (claims_observers.cc): the paper's Simulations 1 and 2, Theorem 1 ---------
sim1.max_steady_state_error.constant:
  full: [-.inf, 2.0e-5]
  quick: [-.inf, 2.0e-6]
  why: "paper: 'always zero'; measured 6.6e-6 (full) / 3.7e-7 (quick): CVODE's tolerance and the transient still decaying 15 s after the step; bound 3x / 5x the measured (an observer that does not converge leaves 1e-3 and more)"
sim1.max_steady_state_error.variable:
  full: [-.inf, 2.0e-5]
  quick: [-.inf, 2.0e-6]
  why: "paper: 'always zero'; measured 6.75e-6 (full) / 4.1e-7 (quick); bound 3x / 5x the measured, as for .constant"
sim1.crosstalk_peak.constant:
  full: [0.2599, 0.2705]
  quick: [0.2599, 0.2705]
  why: "measured 0.2652 N (deterministic, the same in both runs) +- 2 %; the paper's claim is only that (12)'s peak is lower: see .variable"
sim1.crosstalk_peak.variable:
  full: [0.0969, 0.1009]
  quick: [0.0969, 0.1009]
  why: "measured 0.09888 N (deterministic) +- 2 %; the paper's claim, (12) rejects cross-talk better, holds while it stays under .constant's band (0.26)"
sim2.max_steady_state_error.constant:
  full: [-.inf, 5.0e-8]
  quick: [-.inf, 5.0e-8]
  why: "paper: 'always zero'; measured 8.9e-9 (full) / 8.4e-9 (quick); bound ~5x the measured (round-off of the integrator's tolerance)"
sim2.max_steady_state_error.variable:
  full: [-.inf, 1.0e-7]
  quick: [-.inf, 1.0e-7]
  why: "paper: 'always zero'; measured 1.97e-8 (full) / 1.87e-8 (quick); bound ~5x the measured"
sim2.crosstalk_peak.constant:
  full: [0.2599, 0.2705]
  quick: [0.2599, 0.2705]
  why: "the same run as Simulation 1 before 15 s: measured 0.2652 N +- 2 %"
sim2.crosstalk_peak.variable:
  full: [0.0969, 0.1009]
  quick: [0.0969, 0.1009]
  why: "the same run as Simulation 1 before 15 s: measured 0.09888 N +- 2 %"
theorem1.closed_form_max_error:
  full: [5.18e-5, 5.50e-5]
  quick: [5.18e-5, 5.50e-5]
  why: "measured 5.344e-5 N at 100 Hz (deterministic; second order in the sample interval) +- 3 %: a wrong correction term of eq. (12) gives 3e-2 N"

# --- tuning (claims_tuning.cc): issue 7's tuned gain schedule ------------------------------
tune.transient_error_ratio:
  full: [-.inf, 0.7]
  quick: [-.inf, 0.85]
  why: "full: issue 7's goal, >= 30 % lower transient error (ratio <= 0.7; measured 0.633); quick (30 evaluations, 12 s budget): measured 0.765, goal not met, bound +11 %; both runs end on their evaluation count, not the time budget, on this machine"
tune.false_alarms:
  full: [0, 0]
  quick: [0, 1]
  why: "full: goal, no false detection before contact (measured 0); quick: measured 1 with the short tuning budget (the paper's gains: 6), so at most 1"

# --- twin (claims_twin.cc): the learned observer, identification, table and pole ---------
twin.gp_error_without:
  full: [0.0999, 0.1105]
  quick: [0.1229, 0.1358]
  why: "measured 0.1052 N (full) / 0.1293 N (quick, 4 held-out holds) +- 5 % (GP hyperparameter search and CVODE)"
twin.gp_error_with:
  full: [0.1042, 0.1152]
  quick: [0.1268, 0.1402]
  why: "measured 0.1097 N (full) / 0.1335 N (quick) +- 5 %; the paper's 0.07 N is in-sample (see _insample); out of sample the GP does not help on the twin"
twin.gp_error_without_insample:
  full: [0.1227, 0.1356]
  quick: [0.1227, 0.1356]
  why: "measured 0.1291 N (both runs) +- 5 %"
twin.gp_error_with_insample:
  full: [0.01377, 0.01521]
  quick: [0.01377, 0.01521]
  why: "measured 0.01449 N (both runs) +- 5 %; in-sample the GP removes 89 % of the error (paper: 0.07 of 1.27 N)"
ident.stiffness_rel_error:
  full: [0.02548, 0.02816]
  quick: [0.02548, 0.02816]
  why: "measured 0.02682 (both runs) +- 5 % (Ceres, CVODE)"
ident.actuation_rel_error:
  full: [0.02915, 0.03221]
  quick: [0.02915, 0.03221]
  why: "measured 0.03068 (both runs) +- 5 %"
ident.damping_rel_error:
  full: [0.3138, 0.3468]
  quick: [0.3138, 0.3468]
  why: "measured 0.3303 (both runs) +- 5 %: damping is weakly excited on the twin's protocol"
twin.gp_error_without_identified:
  full: [0.0980, 0.1084]
  quick: [0.1191, 0.1316]
  why: "measured 0.1032 N (full) / 0.1254 N (quick) +- 5 %"
twin.gp_error_with_identified:
  full: [0.1066, 0.1178]
  quick: [0.1300, 0.1437]
  why: "measured 0.1122 N (full) / 0.1369 N (quick) +- 5 %"
twin.table.force_no_contact:
  full: [0.0248, 0.0274]
  quick: [0.0248, 0.0274]
  why: "paper: converges to ~0; measured 0.02613 N (both runs) +- 5 %"
twin.table.force_contact:
  full: [0.1025, 0.1133]
  quick: [0.1025, 0.1133]
  why: "paper: clearly non-zero; measured 0.1079 N (both runs) +- 5 %, 4x force_no_contact"
twin.table.direction:
  full: [0.98, 1]
  quick: [0.98, 1]
  why: "y component of a unit vector, measured 0.9956 (both runs): the paper's -y in its mirrored frame (see the note); >= 0.98 is within 11 degrees of the axis"
twin.pole.detection_rate:
  full: [1, 1]
  quick: [1, 1]
  why: "paper: 100 %; met (measured 1)"
twin.pole.false_alarms:
  full: [0, 0]
  quick: [0, 0]
  why: "goal, no false alarm; met (measured 0)"
twin.pole.alignment_pos.mean:
  full: [0.9253, 0.9631]
  quick: [0.9272, 0.9651]
  why: "paper 0.95; measured 0.9442 (full, 2 pole sets) / 0.9461 (quick, 1) +- 2 %"
twin.pole.alignment_pos.std:
  full: [0.0903, 0.1103]
  quick: [0.0823, 0.1006]
  why: "paper 0.12; measured 0.1003 (full) / 0.0915 (quick) +- 10 % (a spread over ~1100 correlated samples moves more than a mean)"
twin.pole.alignment_neg.mean:
  full: [0.9247, 0.9625]
  quick: [0.9436, 0.9821]
  why: "paper 0.92; measured 0.9436 (full) / 0.9628 (quick) +- 2 %"
twin.pole.alignment_neg.std:
  full: [0.1105, 0.1351]
  quick: [0.0679, 0.0830]
  why: "paper 0.08; measured 0.1228 (full) / 0.0755 (quick) +- 10 %"
theorem3.variance_ratio:
  full: [0.97, 1.03]
  quick: [0.95, 1.05]
  why: "Theorem 3: ratio 1; the sample variance of the OU output over T s has relative sd sqrt(2 / (gamma T)) per output, ~0.6 % (full, 1000 s) / 1.3 % (quick, 200 s) over 6 outputs: band ~5 / 4 sd (measured 1.010 / 1.007)"

# --- heldout (claims_heldout.cc): the MuJoCo twins through the held-out protocol ---------
# docs/evaluation.md. Not yet good (issues 18, 19 move them): measured with this code, seed
# 1, full and --quick runs of `softdob_reproduce --only=heldout`; margins for the discrete
# counts of 16-44 contacts and the per-posture biases; the real-time factor has the goal.
heldout.paper_arm.detection_rate:
  full: [0.7182, 0.9182]
  quick: [0.5375, 0.8375]
  why: "measured 0.8182 (full) / 0.6875 (quick), not a goal: +-0.1 (2-4 contacts) full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.masked_contacts:
  full: [4, 10]
  quick: [1, 7]
  why: "measured 7 (full) / 4 (quick), not a goal: +-3 contacts full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.delay_s:
  full: [0.3605, 0.6695]
  quick: [0.378, 0.702]
  why: "measured 0.515 (full) / 0.54 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.duration_error_s:
  full: [6.464, 12.01]
  quick: [7.0, 13.0]
  why: "measured 9.235 (full) / 10 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.false_events_per_min:
  full: [0.8898, 1.653]
  quick: [0.9844, 1.828]
  why: "measured 1.271 (full) / 1.406 (quick), not a goal: +-30 % (at least 0.3 per minute) full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.false_alarm_rate:
  full: [0.02262, 0.04202]
  quick: [0.03266, 0.06066]
  why: "measured 0.03232 (full) / 0.04666 (quick), not a goal: +-30 % (at least 0.002) full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nees_moving:
  full: [7.21, 10.81]
  quick: [7.274, 10.91]
  why: "measured 9.012 (full) / 9.092 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nees_resting:
  full: [11.07, 16.6]
  quick: [10.4, 15.6]
  why: "measured 13.84 (full) / 13 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.segment_accuracy:
  full: [0.6778, 0.8778]
  quick: [0.5773, 0.8773]
  why: "measured 0.7778 (full) / 0.7273 (quick), not a goal: +-0.1 (2-4 contacts) full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.arc_error:
  full: [0.1439, 0.2673]
  quick: [0.1611, 0.2991]
  why: "measured 0.2056 (full) / 0.2301 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.force_ratio_median:
  full: [0.6372, 1.183]
  quick: [0.6108, 1.134]
  why: "measured 0.9103 (full) / 0.8726 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.direction_cosine_median:
  full: [0.8802, 1.0]
  quick: [0.8507, 1.0]
  why: "measured 0.9802 (full) / 0.9507 (quick), not a goal: +-0.1 full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.detection_rate:
  full: [0.65, 0.85]
  quick: [0.475, 0.775]
  why: "measured 0.75 (full) / 0.625 (quick), not a goal: +-0.1 (2-4 contacts) full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.masked_contacts:
  full: [5, 11]
  quick: [1, 7]
  why: "measured 8 (full) / 4 (quick), not a goal: +-3 contacts full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.delay_s:
  full: [0.413, 0.767]
  quick: [0.441, 0.819]
  why: "measured 0.59 (full) / 0.63 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.duration_error_s:
  full: [5.698, 10.58]
  quick: [6.255, 11.62]
  why: "measured 8.14 (full) / 8.935 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.false_events_per_min:
  full: [0.2085, 0.8085]
  quick: [0.1688, 0.7688]
  why: "measured 0.5085 (full) / 0.4688 (quick), not a goal: +-30 % (at least 0.3 per minute) full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.false_alarm_rate:
  full: [8.321e-05, 0.004083]
  quick: [0.0, 0.002833]
  why: "measured 0.002083 (full) / 0.0008332 (quick), not a goal: +-30 % (at least 0.002) full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.nees_moving:
  full: [6.633, 9.949]
  quick: [6.955, 10.43]
  why: "measured 8.291 (full) / 8.694 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.nees_resting:
  full: [7.691, 11.54]
  quick: [8.054, 12.08]
  why: "measured 9.614 (full) / 10.07 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.segment_accuracy:
  full: [0.6576, 0.8576]
  quick: [0.45, 0.75]
  why: "measured 0.7576 (full) / 0.6 (quick), not a goal: +-0.1 (2-4 contacts) full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.arc_error:
  full: [0.1022, 0.1898]
  quick: [0.09358, 0.1738]
  why: "measured 0.146 (full) / 0.1337 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.force_ratio_median:
  full: [0.5382, 0.9994]
  quick: [0.5936, 1.102]
  why: "measured 0.7688 (full) / 0.8481 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.nominal.direction_cosine_median:
  full: [0.8833, 1.0]
  quick: [0.8489, 1.0]
  why: "measured 0.9833 (full) / 0.9489 (quick), not a goal: +-0.1 full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.gp_error_without:
  full: [0.05416, 0.08124]
  quick: [0.04394, 0.06591]
  why: "measured 0.0677 (full) / 0.05492 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.gp_error_with:
  full: [0.05304, 0.07956]
  quick: [0.04093, 0.0614]
  why: "measured 0.0663 (full) / 0.05116 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.paper_arm.realtime_factor:
  full: [10, .inf]
  quick: [10, .inf]
  why: "goal: at least 10x real time per CPU second (issue 16); met: 18.9 (full) / 19.5 (quick) on a loaded 2-core VM"
heldout.soft_arm.detection_rate:
  full: [0.6273, 0.8273]
  quick: [0.475, 0.775]
  why: "measured 0.7273 (full) / 0.625 (quick), not a goal: +-0.1 (2-4 contacts) full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.masked_contacts:
  full: [1, 7]
  quick: [1, 7]
  why: "measured 4 (full) / 4 (quick), not a goal: +-3 contacts full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.delay_s:
  full: [0.3675, 0.6825]
  quick: [0.4515, 0.8385]
  why: "measured 0.525 (full) / 0.645 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.duration_error_s:
  full: [1.155, 2.145]
  quick: [0.7245, 1.345]
  why: "measured 1.65 (full) / 1.035 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.false_events_per_min:
  full: [10.32, 19.17]
  quick: [8.531, 15.84]
  why: "measured 14.75 (full) / 12.19 (quick), not a goal: +-30 % (at least 0.3 per minute) full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.false_alarm_rate:
  full: [0.1348, 0.2503]
  quick: [0.1385, 0.2572]
  why: "measured 0.1925 (full) / 0.1978 (quick), not a goal: +-30 % (at least 0.002) full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nees_moving:
  full: [24.48, 36.72]
  quick: [20.1, 30.16]
  why: "measured 30.6 (full) / 25.13 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nees_resting:
  full: [5.838, 8.756]
  quick: [6.51, 9.766]
  why: "measured 7.297 (full) / 8.138 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.segment_accuracy:
  full: [0.525, 0.725]
  quick: [0.55, 0.85]
  why: "measured 0.625 (full) / 0.7 (quick), not a goal: +-0.1 (2-4 contacts) full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.arc_error:
  full: [0.1045, 0.1941]
  quick: [0.1219, 0.2263]
  why: "measured 0.1493 (full) / 0.1741 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.force_ratio_median:
  full: [1.858, 3.45]
  quick: [0.6781, 1.259]
  why: "measured 2.654 (full) / 0.9687 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.direction_cosine_median:
  full: [0.2066, 0.4066]
  quick: [0.7894, 0.9894]
  why: "measured 0.3066 (full) / 0.8894 (quick), not a goal: +-0.1 full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.detection_rate:
  full: [0.5591, 0.7591]
  quick: [0.475, 0.775]
  why: "measured 0.6591 (full) / 0.625 (quick), not a goal: +-0.1 (2-4 contacts) full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.masked_contacts:
  full: [7, 13]
  quick: [1, 7]
  why: "measured 10 (full) / 4 (quick), not a goal: +-3 contacts full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.delay_s:
  full: [0.434, 0.806]
  quick: [0.4795, 0.8905]
  why: "measured 0.62 (full) / 0.685 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.duration_error_s:
  full: [1.197, 2.223]
  quick: [0.945, 1.755]
  why: "measured 1.71 (full) / 1.35 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.false_events_per_min:
  full: [10.86, 20.16]
  quick: [8.531, 15.84]
  why: "measured 15.51 (full) / 12.19 (quick), not a goal: +-30 % (at least 0.3 per minute) full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.false_alarm_rate:
  full: [0.1392, 0.2586]
  quick: [0.1453, 0.2699]
  why: "measured 0.1989 (full) / 0.2076 (quick), not a goal: +-30 % (at least 0.002) full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.nees_moving:
  full: [23.9, 35.85]
  quick: [20.23, 30.34]
  why: "measured 29.87 (full) / 25.28 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.nees_resting:
  full: [6.156, 9.234]
  quick: [6.317, 9.476]
  why: "measured 7.695 (full) / 7.897 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.segment_accuracy:
  full: [0.6241, 0.8241]
  quick: [0.65, 0.95]
  why: "measured 0.7241 (full) / 0.8 (quick), not a goal: +-0.1 (2-4 contacts) full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.arc_error:
  full: [0.08085, 0.1501]
  quick: [0.1276, 0.237]
  why: "measured 0.1155 (full) / 0.1823 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.force_ratio_median:
  full: [2.063, 3.83]
  quick: [0.8593, 1.596]
  why: "measured 2.946 (full) / 1.228 (quick), not a goal: +-30 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.nominal.direction_cosine_median:
  full: [0.139, 0.339]
  quick: [0.7251, 0.9251]
  why: "measured 0.239 (full) / 0.8251 (quick), not a goal: +-0.1 full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.gp_error_without:
  full: [0.06029, 0.09043]
  quick: [0.08257, 0.1239]
  why: "measured 0.07536 (full) / 0.1032 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.gp_error_with:
  full: [0.05687, 0.08531]
  quick: [0.07412, 0.1112]
  why: "measured 0.07109 (full) / 0.09265 (quick), not a goal: +-20 % full; the quick band has wider rate margins (fewer contacts)"
heldout.soft_arm.realtime_factor:
  full: [10, .inf]
  quick: [10, .inf]
  why: "goal: at least 10x real time per CPU second (issue 16); met: 38.2 (full) / 37.9 (quick) on a loaded 2-core VM"
