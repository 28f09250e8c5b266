#!/usr/bin/env python3
"""Rewrites the heldout.* entries of bands.yaml from a full and a quick results.json.

  scripts/heldout_bands.py benchmarks/reproduce/bands.yaml FULL/results.json QUICK/results.json

Each heldout claim gets the goal band of issues 16, 18 and 19 where both runs meet the goal,
else the measured value with a margin (wider in --quick, whose runs are shorter). Run it only
after a change of method, with the runs of that method, and say in the commit what changed:
a band is never widened to let a run pass."""
import json, re, sys
bands_path, full_path, quick_path = sys.argv[1:4]
def load(p):
    return {c["id"]: c["value"] for c in json.load(open(p))["claims"] if c["id"].startswith("heldout.")}
F, Q = load(full_path), load(quick_path)
NQ = {"paper_arm": 9, "soft_arm": 6}
def g(x): return float("%.4g" % x)
def target(metric, arm):
    n = NQ[arm]
    return {"false_alarm_rate": ((0.005, 0.02), "issue 18: within [0.5 %, 2 %] for the nominal 1 %"),
            "false_events_per_min": ((0, 1), "issue 18: <= 1 false event per minute"),
            "nees_moving": ((0.5 * n, 2 * n), f"issue 18: [0.5, 2] x nq = {n}"),
            "nees_resting": ((0.5 * n, 2 * n), f"issue 18: [0.5, 2] x nq = {n}"),
            "detection_rate": ((0.95, 1), "issue 18: >= 0.95"),
            "masked_contacts": ((0, 0), "issue 18: no masked contact"),
            "delay_s": ((0, 0.5), "issue 18: median delay <= 0.5 s"),
            "segment_accuracy": ((0.9, 1), "issue 18: >= 0.9"),
            "duration_error_s": ((0, 0.5), "issue 18: median <= 0.5 s"),
            "force_ratio_median": ((0.85, 1.15), "issue 18: within [0.85, 1.15]"),
            "direction_cosine_median": ((0.95, 1), "issue 18: >= 0.95"),
            "gp_error_ratio": ((0, 1.1), "issue 19: <= 1.1 with the paper's 9 holds"),
            "gp_error_worst_hold_ratio": ((0, 1.1), "issue 19: <= 1.1 at every held-out posture"),
            "gp_error_ratio_rich": ((0, 0.5), "issue 19: <= 0.5 after the richer training protocol"),
            "gp_error_worst_hold_ratio_rich": ((0, 1.1), "issue 19: no held-out posture above 1.1"),
            "gp_error_insample_reduction": ((10, float("inf")), "issue 19: in-sample reduction >= 10x")}.get(metric)
def margin(metric, v, quick):
    w = 1.5 if quick else 1.0
    if metric in ("detection_rate", "segment_accuracy"): lo, hi = v - 0.1 * w, min(1, v + 0.1 * w)
    elif metric == "masked_contacts": lo, hi = max(0, v - 3), v + 3
    elif metric == "false_alarm_rate": d = max(0.3 * w * v, 0.002); lo, hi = max(0, v - d), v + d
    elif metric == "false_events_per_min": d = max(0.3 * w * v, 0.3); lo, hi = max(0, v - d), v + d
    elif metric.startswith("nees"): lo, hi = v * (1 - 0.2 * w), v * (1 + 0.2 * w)
    elif metric == "direction_cosine_median": lo, hi = v - 0.1 * w, min(1, v + 0.1 * w)
    elif metric.startswith("gp_error"): lo, hi = v * (1 - 0.2 * w), v * (1 + 0.2 * w)
    else: lo, hi = max(0, v * (1 - 0.3 * w)), v * (1 + 0.3 * w)
    return g(lo), g(hi)
entries = {}
for cid in sorted(F):
    if cid not in Q: continue
    parts = cid.split(".")
    arm, metric = parts[1], parts[-1]
    if metric == "realtime_factor":
        entries[cid] = ("[10, .inf]", "[10, .inf]", f"goal: at least 10x real time per CPU second (issue 16); met: {F[cid]:.3g} (full) / {Q[cid]:.3g} (quick) on a loaded 2-core VM")
        continue
    f, q = F[cid], Q[cid]
    t = target(metric, arm)
    if t and t[0][0] <= f <= t[0][1] and t[0][0] <= q <= t[0][1]:
        b = "[%s, %s]" % (g(t[0][0]), g(t[0][1]))
        entries[cid] = (b, b, f"goal ({t[1]}); met: {f:.4g} (full) / {q:.4g} (quick)")
    else:
        fl, fh = margin(metric, f, False); ql, qh = margin(metric, q, True)
        goal = f"; the goal ({t[1]}) is not met" if t else ""
        entries[cid] = (f"[{fl}, {fh}]", f"[{ql}, {qh}]", f"measured {f:.4g} (full) / {q:.4g} (quick), not a goal{goal}; margins as for issue 16's bands")
text = open(bands_path).read()
# Drop every heldout.* entry, then append the new block.
lines = text.split("\n"); out = []; skip = False
for ln in lines:
    if ln.startswith("# --- heldout"): continue
    if re.match(r"^heldout\.", ln): skip = True; continue
    if skip and (ln.startswith("  ") ): continue
    skip = False; out.append(ln)
text = "\n".join(out).rstrip("\n") + "\n"
block = ["", "# --- heldout (claims_heldout.cc): the MuJoCo twins, issue 18's targets where met (generated"
         " from the full and --quick runs by scripts/heldout_bands.py; see each why) ---"]
for cid, (fb, qb, why) in entries.items():
    block += [f"{cid}:", f"  full: {fb}", f"  quick: {qb}", f"  why: \"{why}\""]
open(bands_path, "w").write(text + "\n".join(block) + "\n")
print(len(entries), "heldout entries")
