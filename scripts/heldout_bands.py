#!/usr/bin/env python3
"""Rewrites the heldout.* entries of bands.yaml from a full and a quick results.json.

  scripts/heldout_bands.py benchmarks/reproduce/bands.yaml FULL/results.json QUICK/results.json

The rule (bands.yaml's header; bands_test.py checks it for every entry with a goal):
  - a claim with a goal gets `goal: [lo, hi]`; where the run's value meets the goal the band
    is the goal; where not, the hull of the goal's region and (value -+ margin): a one-sided
    goal (>= g) gives [value - margin, the goal's upper end], an interval goal [a, b] gives
    [min(a, value - m), max(b, value + m)]. Reaching the goal passes, moving away fails.
  - a rate whose goal lies above 0 never gets a lower bound of 0 (a detector that never
    fires must fail): the band's floor is then min(a tenth of the goal's lower end, half the
    value). The one exception is a value measured as exactly 0 today (the band must hold
    today's value): its `why` says "measured 0" and what catches a silent detector instead.
  - a claim without a goal keeps value +- margin and its `why` says "measured, no goal".
Run it only after a change of method, with the runs of that method, and say in the commit
what changed: a band is never widened to let a run pass."""
import json
import math
import os
import re
import sys

NQ = {"paper_arm": 9, "soft_arm": 6, "mini_arm": 12}
INF = float("inf")


def g(x):
    return x if math.isinf(x) else float("%.4g" % x)


def yaml_num(x):
    return ".inf" if x == INF else "-.inf" if x == -INF else repr(g(x))


def goal(metric, arm):
    """(region [lo, hi], where it comes from) or None for a descriptive claim."""
    n = NQ[arm]
    return {
        "false_alarm_rate": ((0.005, 0.02), "within [0.5 %, 2 %] for the nominal 1 %"),
        "false_events_per_min": ((0.5, 2), "within a factor 2 of the --false_event_rate set (1 per minute)"),
        "false_events_per_min_holds": ((0.5, 2), "within a factor 2 of the rate set (1 per minute)"),
        "false_events_per_min_motion": ((0.5, 2), "within a factor 2 of the rate set (1 per minute)"),
        "false_events_per_min_fast_motion": ((0.5, 2), "within a factor 2 of the rate set, on motion twice as fast"),
        "false_events_per_min_table_no_contact": ((0.5, 2), "within a factor 2 of the rate set (1 per minute)"),
        "free_time_in_events_share": ((0, 0.05), "<= 5 % of the contact-free time inside an event"),
        "detection_rate_above_level": ((0.95, 1), ">= 0.95 over the contacts above the sensitivity map's level"),
        "end_latency_s": ((0, 0.3), "the release decided within 0.3 s of the end it dates"),
        "nees_moving": ((0.5 * n, 2 * n), f"[0.5, 2] x nq = {n}"),
        "nees_resting": ((0.5 * n, 2 * n), f"[0.5, 2] x nq = {n}"),
        "detection_rate": ((0.95, 1), ">= 0.95"),
        "masked_contacts": ((0, 0), "no masked contact"),
        "delay_s": ((0, 0.4), "median delay <= 0.4 s"),
        "segment_accuracy": ((0.9, 1), ">= 0.9"),
        "arc_error": ((0, 0.1), "median arc error <= 0.1 segment lengths"),
        "duration_error_s": ((0, 0.3), "median |t_end - t_off| <= 0.3 s"),
        "force_ratio_median": ((0.85, 1.15), "within [0.85, 1.15]"),
        "direction_cosine_median": ((0.95, 1), ">= 0.95"),
        "force_ratio_within": ((0.8, 1), ">= 80 % of the pushes with a force ratio in [0.67, 1.5]"),
        "set_coverage": ((0.85, 0.95), "the true point in the 90 % credible set for 85-95 % of pushes"),
        "one_segment_accuracy": ((0.9, 1), ">= 0.9 over the pushes whose credible set lies in one segment"),
        "unflagged_over_3x": ((0, 0), "no force above 3x the true one on an event not flagged ambiguous"),
        "gp_error_ratio": ((0, 1.1), "<= 1.1 with the paper's 9 holds (a guard: 1 while the gate is closed)"),
        "gp_error_worst_hold_ratio": ((0, 1.1), "<= 1.1 at every held-out posture"),
        "gp_error_ratio_rich": ((0, 0.5), "<= 0.5 after the richer training protocol"),
        "gp_error_worst_hold_ratio_rich": ((0, 1.1), "no held-out posture above 1.1"),
        "gp_error_insample_reduction": ((10, INF), "in-sample reduction >= 10x"),
        "realtime_factor": ((10, INF), ">= 10x real time per CPU second"),
    }.get(metric)


def margin(metric, v, quick):
    """(lo, hi) of value -+ margin: a few % for round-off where the seeds fix the value,
    wider for counts and rates a posture set moves (a tenth in a rate over 30-40 pushes),
    and 1.5x wider in --quick (one seed, a third of the pushes)."""
    w = 1.5 if quick else 1.0
    if metric in ("detection_rate", "detection_rate_above_level", "above_level_share", "free_time_in_events_share",
                  "segment_accuracy", "direction_cosine_median", "force_ratio_within",
                  "set_coverage", "one_segment_accuracy", "one_segment_share", "flagged_share"):
        return v - 0.1 * w, min(1, v + 0.1 * w)
    if metric in ("masked_contacts", "unflagged_over_3x"):
        return max(0, v - 3), v + 3
    if metric == "false_alarm_rate":
        d = max(0.3 * w * v, 0.002)
        return max(0, v - d), v + d
    if metric.startswith("false_events_per_min"):
        d = max(0.3 * w * v, 0.3)
        return max(0, v - d), v + d
    if metric == "gp_gate_open_fraction" or metric == "gp_gate_open_fraction_rich":
        d = max(0.1 * w * v, 0.02)
        return max(0, v - d), min(1, v + d)
    if metric.startswith("nees") or metric.startswith("gp_"):
        return v * (1 - 0.2 * w), v * (1 + 0.2 * w)
    if metric == "realtime_factor":
        return v * 0.5, v * 2
    return max(0, v * (1 - 0.3 * w)), v * (1 + 0.3 * w)


def band(metric, arm, v, quick):
    """The band for value v by the rule above, and whether v meets the goal."""
    t = goal(metric, arm)
    lo, hi = margin(metric, v, quick)
    if t is None:
        return (g(lo), g(hi)), None
    (a, b), _ = t
    if a <= v <= b:
        return (a, b), True
    # The hull: for a one-sided goal (>= a, up to b = 1 or .inf) hi is the goal's own end.
    lo, hi = min(a, lo), max(b, hi)
    if a > 0 and v > 0:
        lo = max(lo, min(0.1 * a, 0.5 * v))  # never 0 for a rate that must be positive
    return (g(lo), g(hi)), False


def load(path):
    return {c["id"]: c["value"] for c in json.load(open(path))["claims"] if c["id"].startswith("heldout.")}


def entry(cid, full, quick):
    parts = cid.split(".")
    arm, metric = parts[1], parts[-1]
    fb, fmet = band(metric, arm, full, False)
    qb, qmet = band(metric, arm, quick, True)
    t = goal(metric, arm)
    lines = [f"{cid}:", f"  full: [{yaml_num(fb[0])}, {yaml_num(fb[1])}]",
             f"  quick: [{yaml_num(qb[0])}, {yaml_num(qb[1])}]"]
    if t is None:
        why = f"measured, no goal: {full:.4g} (full, mean over the evaluation seeds) / {quick:.4g} (quick); value +- margin"
    else:
        (a, b), text = t
        lines.append(f"  goal: [{yaml_num(a)}, {yaml_num(b)}]")
        state = {True: "met", False: "not met"}
        zero = [k for k, v in (("full", full), ("quick", quick)) if v == 0 and a > 0]
        why = (f"goal {text}; full {full:.4g} (mean over the evaluation seeds, goal {state[fmet]}), quick "
               f"{quick:.4g} (goal {state[qmet]}); where not met the band is the hull of the goal and the value -+ margin")
        if zero:
            why += ("; measured 0 in the " + " and ".join(zero) + " run (no contact-free sample above ON: a "
                    "conservative covariance), so its band starts at 0; a detector that never fires fails "
                    "detection_rate's band instead")
    lines.append(f"  why: \"{why}\"")
    return lines


def main(argv):
    if len(argv) != 4:
        sys.exit(__doc__)
    bands_path, full_path, quick_path = argv[1:4]
    F, Q = load(full_path), load(quick_path)
    missing = sorted(set(F) ^ set(Q))
    if missing:
        sys.exit("heldout_bands.py: the two runs' heldout ids differ: " + ", ".join(missing))
    text = open(bands_path).read()
    out, skip = [], False
    for ln in text.split("\n"):
        if ln.startswith("# --- heldout"):
            continue
        if re.match(r"^heldout\.", ln):
            skip = True
            continue
        if skip and ln.startswith("  "):
            continue
        skip = False
        out.append(ln)
    block = ["", "# --- heldout (claims_heldout.cc): the MuJoCo twins; generated from the full and --quick runs "
                 "by scripts/heldout_bands.py (the rule in its docstring and this file's header) ---"]
    for cid in sorted(F):
        block += entry(cid, F[cid], Q[cid])
    with open(bands_path + ".tmp", "w") as f:
        f.write("\n".join(out).rstrip("\n") + "\n" + "\n".join(block) + "\n")
    os.replace(bands_path + ".tmp", bands_path)
    print(len(F), "heldout entries")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
