#!/usr/bin/env python3
"""Summary of scripts/demo.sh: reads the summary.json / CSV files each step wrote under
OUT, prints a few lines per step and writes the same numbers to OUT/results.json.

  demo_summary.py OUT

Ground truth (the twin's true contact forces and push events) is read from the twin's
logs; the estimates never see it.

Per estimated run (table_50kPa, table_75kPa, pole, pole_tuned) a `tiling` line and block
say whether the events are contacts or a tiling of the run: from the twin's per-sample true
force (twin/<run>_log.csv, f_ext0..2; contact-free: ||f_ext|| <= 1e-9 N) against
events.csv's [t_start, t_end] and estimate.csv's above_on column:
  run_in_events        fraction of the run's samples inside an event
  free_in_events       fraction of the contact-free samples inside an event (0 for events
                       that cover only the contacts, near 1 for a tiling)
  median_event_s, median_contact_s
                       median event duration against the median duration of the true
                       contacts (maximal runs of samples with force, runs less than 0.5 s
                       apart merged: a push that bounces off and back is one contact)
  above_on, free_above_on
                       fraction of all samples, and of the contact-free ones, above the
                       detector's ON threshold (the contact-free one is the per-sample
                       false alarm rate, nominally --false_alarm_rate)
"""
import bisect
import csv
import json
import math
import os
import statistics
import sys

# ||f_ext|| at or below this is "no contact": the twin writes exactly 0 without contact, and
# its contact forces are many orders of magnitude larger (the smallest non-zero sample of
# the demo's pole run is 0.12 N).
FORCE_ZERO_N = 1e-9
# True contacts closer than this are one contact: a push often touches, bounces off for
# ~0.06 s and touches again, and softdob_estimate's default --min_off_duration (0.5 s)
# cannot end an event in a shorter gap either.
CONTACT_GAP_S = 0.5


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


def read_columns(path, names):
    """{name: [float]} for the named columns of a CSV ('#' lines skipped); a missing column
    is left out."""
    with open(path, encoding="utf-8") as f:
        rows = csv.reader(line for line in f if not line.startswith("#"))
        header = next(rows)
        idx = {n: header.index(n) for n in names if n in header}
        cols = {n: [] for n in idx}
        for r in rows:
            for n, i in idx.items():
                cols[n].append(float(r[i]))
    return cols


def true_contacts(t, free, gap=CONTACT_GAP_S):
    """[t_first, t_end) of each true contact: the maximal runs of samples with force, runs
    less than `gap` seconds apart merged; t_end is the next contact-free sample (the last
    sample for a contact still on at the end)."""
    spans, begin = [], None
    for k, f in enumerate(free):
        if not f and begin is None:
            begin = k
        if f and begin is not None:
            spans.append((t[begin], t[k]))
            begin = None
    if begin is not None:
        spans.append((t[begin], t[-1]))
    merged = []
    for a, b in spans:
        if merged and a - merged[-1][1] < gap:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    return merged


def inside_events(t, events):
    """Per sample of t (sorted): is it inside some event's [t_start, t_end]?"""
    inside = [False] * len(t)
    for e in events:
        for k in range(bisect.bisect_left(t, e["t_start"]), bisect.bisect_right(t, e["t_end"])):
            inside[k] = True
    return inside


def median(xs):
    return statistics.median(xs) if xs else None


def fraction(flags):
    return sum(flags) / len(flags) if flags else None


def above_on_fractions(est_csv, t, free):
    """(fraction of estimate.csv's samples above ON, the same over the contact-free ones);
    Nones without an above_on column. Each estimate sample takes the truth of the last
    truth sample at or before it (both logs are on the twin's sample grid)."""
    cols = read_columns(est_csv, ["t", "above_on"])
    if "above_on" not in cols or "t" not in cols:
        return None, None
    on = [v > 0.5 for v in cols["above_on"]]
    at = [max(0, bisect.bisect_right(t, te + 1e-9) - 1) for te in cols["t"]]
    return fraction(on), fraction([o for o, k in zip(on, at) if free[k]])


def tiling_result(est_dir, truth_log):
    """The tiling block of one estimated run (module docstring); None without events.csv."""
    ev_path = os.path.join(est_dir, "events.csv")
    if not os.path.exists(ev_path):
        return None
    events = read_csv(ev_path)
    truth = read_columns(truth_log, ["t", "f_ext0", "f_ext1", "f_ext2"])
    t = truth["t"]
    free = [norm((a, b, c)) <= FORCE_ZERO_N
            for a, b, c in zip(truth["f_ext0"], truth["f_ext1"], truth["f_ext2"])]
    inside = inside_events(t, events)
    contacts = true_contacts(t, free)
    above, free_above = above_on_fractions(os.path.join(est_dir, "estimate.csv"), t, free)
    return {
        "events": len(events),
        "true_contacts": len(contacts),
        "run_in_events": fraction(inside),
        "free_in_events": fraction([i for i, f in zip(inside, free) if f]),
        "median_event_s": median([e["t_end"] - e["t_start"] for e in events]),
        "median_contact_s": median([b - a for a, b in contacts]),
        "above_on": above,
        "free_above_on": free_above,
    }


def pct(x):
    return "n/a" if x is None else "%.0f %%" % (100 * x)


def sec(x):
    return "n/a" if x is None else "%.2f s" % x


def tiling_line(name, r):
    return ("%s: %s of the contact-free time inside an event (events cover %s of the run); "
            "median event %s, median true contact %s (%d events, %d contacts); %s of the "
            "samples above ON, %s of the contact-free ones" % (
                name, pct(r["free_in_events"]), pct(r["run_in_events"]),
                sec(r["median_event_s"]), sec(r["median_contact_s"]), r["events"],
                r["true_contacts"], pct(r["above_on"]), pct(r["free_above_on"])))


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


def plateau_force(truth, t0, t1):
    """||mean true force|| over [t0, t1] (the event's plateau), 0 without a sample."""
    idx = [k for k, t in enumerate(truth["t"]) if t0 <= t <= t1]
    if not idx:
        return 0.0
    return norm([sum(truth["f_ext%d" % a][k] for k in idx) / len(idx) for a in range(3)])


def pole_result(est_dir, events_csv, truth_log):
    """Detection and localisation of the pole pushes: a push is right when its event's
    segment is the push's; flagged when the event's inference is ambiguous (flags != 0);
    its force ratio is ||f|| over the twin's true force averaged over the event's plateau."""
    pushes = read_csv(events_csv)
    ev_path = os.path.join(est_dir, "events.csv")
    events = read_csv(ev_path) if os.path.exists(ev_path) else []
    truth = read_columns(truth_log, ["t", "f_ext0", "f_ext1", "f_ext2"])
    matched, unmatched = match_pushes(events, pushes)
    detected = [m for m in matched if m is not None]
    right = flagged = right_or_flagged = 0
    ratios = []
    for p, m in zip(pushes, matched):
        if m is None or "segment" not in events[m]:
            continue
        e = events[m]
        ok = int(e["segment"]) == int(p["segment"])
        amb = e.get("flags", 0) != 0
        right += ok
        flagged += amb
        right_or_flagged += ok or amb
        if "t_plateau_from" in e:
            f_true = plateau_force(truth, e["t_plateau_from"], e["t_plateau_to"])
            if f_true > 0.05:
                ratios.append(e["f_norm"] / f_true)
    delays = sorted(events[m]["t_detect"] - p["t_start"] for p, m in zip(pushes, matched)
                    if m is not None)
    return {
        "pushes": len(pushes),
        "detected": len(detected),
        "unmatched_events": unmatched,
        "right_segment": right,
        "flagged": flagged,
        "right_or_flagged": right_or_flagged,
        "force_ratios": ratios,
        "force_ratio_max": max(ratios) if ratios else None,
        "median_delay_s": delays[len(delays) // 2] if delays else None,
    }


def add_tiling(res, lines, key, name, est_dir, truth_log):
    """res[key]["tiling"] and its summary line, when the run has events.csv."""
    r = tiling_result(est_dir, truth_log)
    if r is not None:
        res[key]["tiling"] = r
        lines.append(tiling_line(name, r))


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
        add_tiling(res, lines, run, run, os.path.join(out, "estimate_" + run),
                   os.path.join(out, "twin", run + "_log.csv"))

    for tag, d in (("pole", "estimate_pole_set0"), ("pole_tuned", "estimate_pole_set0_tuned")):
        if not os.path.isdir(os.path.join(out, d)):
            continue
        r = pole_result(os.path.join(out, d), os.path.join(out, "twin", "pole_set0_events.csv"),
                        os.path.join(out, "twin", "pole_set0_log.csv"))
        res[tag] = r
        lines.append("%s: %d/%d pushes detected, %d extra events, right segment %d/%d (%d flagged "
                     "ambiguous; right or flagged %d/%d), force / true force %s, median delay %s s" % (
                         "pole (learned observer)" if tag == "pole" else
                         "pole (tuned schedule + GP)", r["detected"], r["pushes"],
                         r["unmatched_events"], r["right_segment"], r["pushes"], r["flagged"],
                         r["right_or_flagged"], r["pushes"],
                         "%.2f-%.2f" % (min(r["force_ratios"]), max(r["force_ratios"]))
                         if r["force_ratios"] else "n/a",
                         "%.2f" % r["median_delay_s"] if r["median_delay_s"] is not None
                         else "n/a"))
        add_tiling(res, lines, tag, "pole (learned observer)" if tag == "pole" else
                   "pole (tuned schedule + GP)", os.path.join(out, d),
                   os.path.join(out, "twin", "pole_set0_log.csv"))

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
