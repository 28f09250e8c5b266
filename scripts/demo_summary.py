#!/usr/bin/env python3
"""Summary of scripts/demo.sh: reads the summary.json / CSV files each step wrote under
OUT, prints a few lines per step and writes the same numbers to OUT/results.json.

  demo_summary.py OUT

Ground truth (the twin's true contact forces and push events) is read from the twin's
logs; the estimates never see it.
"""
import csv
import json
import math
import os
import sys


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def read_csv(path):
    with open(path, encoding="utf-8") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header, data = rows[0], rows[1:]
    return [{k: float(v) for k, v in zip(header, r)} for r in data]


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def match_pushes(events, pushes, late=2.0):
    """Each true push [t_start, t_end] is matched to the first detected event whose
    detection time falls in [t_start, t_end + late]; an event matches one push at most."""
    used, matched = set(), []
    for p in pushes:
        hit = None
        for i, e in enumerate(events):
            if i not in used and p["t_start"] <= e["t_detect"] <= p["t_end"] + late:
                hit = i
                break
        if hit is not None:
            used.add(hit)
        matched.append(hit)
    return matched, len(events) - len(used)


def pole_result(est_dir, events_csv):
    pushes = read_csv(events_csv)
    ev_path = os.path.join(est_dir, "events.csv")
    events = read_csv(ev_path) if os.path.exists(ev_path) else []
    matched, unmatched = match_pushes(events, pushes)
    detected = [m for m in matched if m is not None]
    right = sum(1 for p, m in zip(pushes, matched)
                if m is not None and "segment" in events[m]
                and int(events[m]["segment"]) == int(p["segment"]))
    delays = sorted(events[m]["t_detect"] - p["t_start"] for p, m in zip(pushes, matched)
                    if m is not None)
    return {
        "pushes": len(pushes),
        "detected": len(detected),
        "unmatched_events": unmatched,
        "right_segment": right,
        "median_delay_s": delays[len(delays) // 2] if delays else None,
    }


def main(out):
    res = {}
    lines = []
    twin = load(os.path.join(out, "twin", "summary.json"))
    res["twin"] = {"runs": {r["name"]: r["duration_s"] for r in twin["runs"]},
                   "wall_seconds": twin["wall_seconds"]}
    lines.append("twin: %d runs (%s), %.0f s of arm time simulated in %.0f s" % (
        len(twin["runs"]), ", ".join(r["name"] for r in twin["runs"]),
        sum(r["duration_s"] for r in twin["runs"]), twin["wall_seconds"]))

    ident = load(os.path.join(out, "identified", "summary.json"))
    stiff = [p for p in ident["parameters"] if p["name"].startswith("stiffness")]
    act = [p for p in ident["parameters"] if p["name"].startswith("actuation")]
    res["identify"] = {
        "stiffness_N_per_m": [p["value"] for p in stiff],
        "stiffness_std_error_N_per_m": [p["std_error"] for p in stiff],
        "actuation": {p["name"]: p["value"] for p in act},
        "rms_before_N": ident["stages"][0]["rms_before"],
        "rms_after_N": ident["stages"][0]["rms_after"],
        "rest_phases": len(ident["rest_phases"]),
        "warnings": len(ident["warnings"]),
    }
    damp = [p for p in ident["parameters"] if p["unit"] == "N s/m"]
    if damp:
        res["identify"]["damping_N_s_per_m"] = [p["value"] for p in damp]
    lines.append("identify: %d rest phases; stiffness %.0f..%.0f N/m (paper 4241, +-%.0f..%.0f "
                 "std. error)%s; statics residual %.3g -> %.3g N; %d warnings" % (
                     len(ident["rest_phases"]), min(p["value"] for p in stiff),
                     max(p["value"] for p in stiff), min(p["std_error"] for p in stiff),
                     max(p["std_error"] for p in stiff),
                     "".join("; %s = %.4g" % (p["name"], p["value"]) for p in act),
                     ident["stages"][0]["rms_before"], ident["stages"][0]["rms_after"],
                     len(ident["warnings"])))
    if damp:
        lines.append("identify: damping %s N s/m (paper 480 650 480 500 840 570 340 640 490)" %
                     " ".join("%.0f" % p["value"] for p in damp))

    psi = load(os.path.join(out, "psi", "summary.json"))
    res["learn_psi"] = {"samples": psi["samples"], "fit_success": psi["fit_success"]}
    lines.append("learn_psi: Algorithm 1 appended %d steady states; GP fit %s" % (
        psi["samples"], "ok" if psi["fit_success"] else "FAILED"))

    tune = load(os.path.join(out, "tune", "summary.json"))
    res["tune"] = {"objective_reference": tune["reference"]["objective"],
                   "objective_tuned": tune["objective_after"],
                   "evaluations": tune["search"]["evaluations"],
                   "tuned_gains": tune["tuned_gains"]}
    lines.append("tune: objective %.4g (paper's eq. 12 gains) -> %.4g in %d evaluations" % (
        tune["reference"]["objective"], tune["objective_after"], tune["search"]["evaluations"]))

    for run in ("table_50kPa", "table_75kPa"):
        s = load(os.path.join(out, "estimate_" + run, "summary.json"))
        truth = read_csv(os.path.join(out, "twin", run + "_log.csv"))[-1]
        f_true = [truth["f_ext%d" % i] for i in range(3)]
        f_hat = s["f_hat_final_N"]
        events = s.get("detection", {}).get("events", [])
        res[run] = {"f_hat_final_N": f_hat, "f_ext_final_N": f_true, "events": len(events)}
        lines.append("%s: final f_hat at the tip [%s] N (|f| %.3f N; true %.3f N); %d contact "
                     "event(s)" % (run, ", ".join("%+.3f" % v for v in f_hat), norm(f_hat),
                                   norm(f_true), len(events)))

    for tag, d in (("pole", "estimate_pole_set0"), ("pole_tuned", "estimate_pole_set0_tuned")):
        if not os.path.isdir(os.path.join(out, d)):
            continue
        r = pole_result(os.path.join(out, d), os.path.join(out, "twin", "pole_set0_events.csv"))
        res[tag] = r
        lines.append("%s: %d/%d pushes detected, %d extra events, right segment %d/%d, median "
                     "delay %s s" % (
                         "pole (learned observer)" if tag == "pole" else
                         "pole (tuned schedule + GP)", r["detected"], r["pushes"],
                         r["unmatched_events"], r["right_segment"], r["pushes"],
                         "%.2f" % r["median_delay_s"] if r["median_delay_s"] is not None
                         else "n/a"))

    tmp = os.path.join(out, ".results.json.tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(res, f, indent=2)
        f.write("\n")
    os.replace(tmp, os.path.join(out, "results.json"))
    for line in lines:
        print("  " + line)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
