#!/usr/bin/env python3
"""README's "Which observer when" table from a full run's results.json (its heldout.* claims).

  scripts/observer_table.py RESULTS.json     print the Markdown table

Each cell is the claim's value (the mean over the evaluation seeds) and, when the run scored
several seeds, the range of the per-seed values in parentheses.
"""
import json
import sys

ROWS = [("detection_rate", "detection rate (overall)", "%.2f"),
        ("detection_rate_above_level", "detection rate above the sensitivity map's level (>= 0.95)", "%.2f"),
        ("above_level_share", "share of contacts above the map's level", "%.2f"),
        ("masked_contacts", "masked contacts (0)", "%.0f"),
        ("delay_s", "median delay [s] (<= 0.4)", "%.2f"),
        ("duration_error_s", "median abs(t_end - t_off) [s] (<= 0.3)", "%.2f"),
        ("end_latency_s", "median release decision after t_end [s] (<= 0.3)", "%.2f"),
        ("free_time_in_events_share", "contact-free time inside events (<= 0.05)", "%.2f"),
        ("false_events_per_min", "false events / min, all contact-free runs (set: 1)", "%.2f"),
        ("false_events_per_min_holds", "false events / min, random holds ([0.5, 2])", "%.2f"),
        ("false_events_per_min_motion", "false events / min, random motion ([0.5, 2])", "%.2f"),
        ("false_events_per_min_fast_motion", "false events / min, motion twice as fast ([0.5, 2])", "%.2f"),
        ("false_alarm_rate", "per-sample false-alarm rate (nominal 1 %; [0.5, 2] %)", "%.3f"),
        ("nees_moving", "NEES moving (nq: 9 paper, 6 soft, 12 mini; [0.5, 2] nq)", "%.1f"),
        ("nees_resting", "NEES resting", "%.1f"),
        ("segment_accuracy", "segment accuracy (>= 0.9)", "%.2f"),
        ("force_ratio_median", "force ratio median ([0.85, 1.15])", "%.2f"),
        ("direction_cosine_median", "direction cosine median (>= 0.95)", "%.2f"),
        ("force_ratio_within", "force ratio in [0.67, 1.5] (>= 0.8)", "%.2f"),
        ("set_coverage", "true point in the 90 % credible set ([0.85, 0.95])", "%.2f"),
        ("set_width_median", "credible set width, median [segment lengths]", "%.2f"),
        ("one_segment_share", "share with a one-segment set", "%.2f"),
        ("one_segment_accuracy", "segment accuracy, one-segment sets (>= 0.9)", "%.2f"),
        ("flagged_share", "share flagged ambiguous", "%.2f"),
        ("unflagged_over_3x", "unflagged forces above 3x (0)", "%.0f"),
        ("contact_model_error", "model error kappa (calibrated on seed 505)", "%.3f")]
COLS = [("paper_arm", ".nominal"), ("paper_arm", ""), ("paper_arm", ".momentum"),
        ("soft_arm", ".nominal"), ("soft_arm", ""), ("soft_arm", ".momentum"),
        ("mini_arm", ".nominal"), ("mini_arm", ""), ("mini_arm", ".momentum")]


def main(path):
    claims = {c["id"]: c for c in json.load(open(path))["claims"]}
    print("| heldout (full run, mean over seeds (range)) | paper nominal | paper learned | paper momentum "
          "| soft nominal | soft learned | soft momentum | mini nominal | mini learned | mini momentum |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for metric, label, fmt in ROWS:
        cells = []
        for arm, infix in COLS:
            c = claims.get("heldout.%s%s.%s" % (arm, infix, metric))
            if c is None or c["value"] is None:
                cells.append("n/a")
                continue
            cell = fmt % c["value"]
            if len(c.get("per_seed") or []) > 1 and None not in c["range"]:
                cell += " (%s-%s)" % tuple(fmt % x for x in c["range"])
            cells.append(cell)
        print("| %s | %s |" % (label, " | ".join(cells)))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
