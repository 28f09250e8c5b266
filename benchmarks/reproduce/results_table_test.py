#!/usr/bin/env python3
"""ctest results_table_check_test: scripts/results_table.py check compares README's results
table with the full run cell for cell, and checks the full and the quick run.

  results_table_test.py RESULTS_TABLE.py WORKDIR

Writes a synthetic full and quick results.json (softdob_reproduce's format) and a README
with the table markers into WORKDIR, `update`s the README from the full run, and checks:
  - the untouched table passes (exit 0), with and without the quick run;
  - each hand edit fails (exit 1) naming the row and the cell: a value, a band, a goal
    cell, the wall time in the text above the table, the column header, an extra row, a
    missing row, a duplicated row, spacing;
  - runs that fail (exit 1): quick ids that differ from the full run's, a quick claim
    outside its band, a full claim outside its band, a quick run given as FULL.json,
    a recorded violation;
  - usage errors and unreadable files exit 2 naming the file (a missing results_full.json
    says who writes it); `update` refuses a quick run; `render` shows the wall time and the
    goal column.
Each failing case asserts the message too, so a check that fails for any README (or for
the wrong reason) fails the control or the case.
"""
import copy
import json
import os
import subprocess
import sys

SCRIPT = None
WORK = None

CLAIMS = [
    # A goal met, a one-sided goal not met, no goal, a '|' in the paper's text.
    {"id": "g.met", "paper": "goal met", "value": 0.98, "unit": "1", "note": "",
     "band": [0.95, 1], "in_band": True, "goal": [0.95, 1], "meets_goal": True},
    {"id": "g.missed", "paper": "goal not met", "value": 0.6332, "unit": "1", "note": "",
     "band": [0.6, None], "in_band": True, "goal": [0.95, None], "meets_goal": False},
    {"id": "m.nogoal", "paper": "measured", "value": 12.5, "unit": "N", "note": "",
     "band": [11.9, 13.1], "in_band": True},
    {"id": "m.pipe", "paper": "||tau_hat||_inf > 0.05 N", "value": 0, "unit": "count",
     "note": "", "band": [None, 2], "in_band": True},
]


def results(quick, wall):
    return {"quick": quick, "seed": 1, "threads": 2, "wall_seconds": wall, "only": "",
            "bands_file": "bands.yaml", "claims": copy.deepcopy(CLAIMS), "violations": []}


def write(name, content):
    path = os.path.join(WORK, name)
    with open(path, "w", encoding="utf-8") as f:
        f.write(json.dumps(content, indent=2) if isinstance(content, dict) else content)
    return path


def run(*args):
    p = subprocess.run([sys.executable, SCRIPT] + list(args), capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def expect(what, args, code, *needles):
    rc, out = run(*args)
    missing = [n for n in needles if n not in out]
    if rc != code or missing:
        sys.stderr.write("results_table_test: FAILED: %s: exit %d (want %d)%s\n%s\n"
                         % (what, rc, code, "; output lacks %s" % missing if missing else "",
                            out))
        sys.exit(1)
    print("results_table_test: ok: %s" % what)
    return out


def readme_with(old, new, base):
    """A copy of the README with `old` (which must occur exactly once) replaced by `new`."""
    if base.count(old) != 1:
        sys.exit("results_table_test: '%s' occurs %d times in the README" % (old, base.count(old)))
    return write("README_edited.md", base.replace(old, new))


def readme_edits(readme, full, quick):
    with open(readme, encoding="utf-8") as f:
        base = f.read()
    row = "| `m.nogoal` | measured | 12.5 | [11.9, 13.1] | - | - | N |\n"
    cases = [
        ("an edited value", "| 0.6332 |", "| 0.64 |", "row `g.missed`, column 'softdob'"),
        ("an edited band", "| [11.9, 13.1] |", "| [11, 14] |", "row `m.nogoal`, column 'band'"),
        ("an edited goal", "| >= 0.95 | no |", "| >= 0.6 | no |", "row `g.missed`, column 'goal'"),
        ("an edited goal met", "| >= 0.95 | no |", "| >= 0.95 | yes |",
         "row `g.missed`, column 'met'"),
        ("an edited wall time", "342 s wall", "0 s wall", "the text above the table"),
        ("an edited column header", "| goal | met |", "| goal | reached |",
         "column header: README has"),
        ("an extra row", row, row + row.replace("m.nogoal", "m.extra"),
         "row `m.extra`: in README's table, not in the full run"),
        ("a missing row", row, "", "row `m.nogoal`: missing from README's table"),
        ("a duplicated row", row, row + row, "row `m.nogoal`: twice"),
        ("changed spacing", "| 12.5 |", "|  12.5 |", "line "),
    ]
    for what, old, new, needle in cases:
        edited = readme_with(old, new, base)
        expect(what, ["check", edited, full, quick], 1, needle)


def run_cases(readme, full_run, quick_run):
    full = write("full.json", full_run)
    quick = write("quick.json", quick_run)

    def variant(name, run, edit):
        r = copy.deepcopy(run)
        edit(r)
        return write(name, r)

    renamed = variant("q_ids.json", quick_run, lambda r: r["claims"][2].update(id="m.renamed"))
    expect("quick ids that differ", ["check", readme, full, renamed], 1,
           "m.nogoal is in the full run, not in the quick run",
           "m.renamed is in the quick run, not in the full run")
    dropped = variant("q_drop.json", quick_run, lambda r: r["claims"].pop(0))
    expect("a quick run without a claim", ["check", readme, full, dropped], 1,
           "g.met is in the full run, not in the quick run")
    outside = variant("q_out.json", quick_run, lambda r: r["claims"][1].update(in_band=False))
    expect("a quick claim outside its band", ["check", readme, full, outside], 1,
           "g.missed = 0.6332 is outside its quick-run band")
    not_quick = variant("q_full.json", quick_run, lambda r: r.update(quick=False))
    expect("a full run given as QUICK.json", ["check", readme, full, not_quick], 1,
           "not a --quick run")
    viol = variant("q_viol.json", quick_run,
                   lambda r: r["violations"].append({"id": "x.stale", "reason": "stale band"}))
    expect("a recorded violation", ["check", readme, full, viol], 1, "x.stale: stale band")
    # The full run: its claims in their bands, a full run of every group.
    f_out = variant("f_out.json", full_run, lambda r: r["claims"][3].update(in_band=False))
    expect("a full claim outside its band", ["check", readme, f_out], 1,
           "m.pipe = 0 is outside its full-run band <= 2")
    f_only = variant("f_only.json", full_run, lambda r: r.update(only="observers"))
    expect("a full run of one group", ["check", readme, f_only], 1, "--only=observers")
    f_seeds = variant("f_seeds.json", full_run, lambda r: r.update(heldout_seeds="303,404"))
    expect("a full run on tuning seeds", ["check", readme, f_seeds], 1, "--heldout_seeds=303,404")
    f_quick = variant("f_quick.json", full_run, lambda r: r.update(quick=True))
    expect("a quick run given as FULL.json", ["check", readme, f_quick], 1, "not a full run")
    expect("update from a quick run", ["update", write("README_q.md", "x"), quick], 2,
           "a --quick run; update takes the full run")
    return full, quick


def usage_cases(readme, full):
    missing = os.path.join(WORK, "benchmarks", "reproduce", "results_full.json")
    expect("a missing results_full.json", ["check", readme, missing], 2,
           missing + ": no such file (scripts/reproduce.sh writes it")
    expect("an unreadable QUICK.json", ["check", readme, full, write("bad.json", "{")], 2,
           "bad.json: not JSON")
    expect("a results.json without claims", ["check", readme, write("nc.json", {"quick": 0})],
           2, "nc.json: not a softdob_reproduce results.json")
    expect("a README without markers", ["check", write("plain.md", "no table\n"), full], 2,
           "plain.md: no results table")
    expect("no arguments", [], 2, "usage error")
    expect("check with one file", ["check", readme], 2, "usage error")


def main():
    global SCRIPT, WORK
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    SCRIPT, WORK = sys.argv[1], sys.argv[2]
    os.makedirs(WORK, exist_ok=True)
    full_run, quick_run = results(False, 342.4), results(True, 61.7)
    readme = write("README.md", "# x\n\n<!-- results-table:begin -->\nold\n"
                   "<!-- results-table:end -->\n\nafter\n")
    full = write("full.json", full_run)
    quick = write("quick.json", quick_run)
    expect("update", ["update", readme, full], 0, "4 claims")
    out = expect("render of the full run", ["render", full], 0, "342 s wall",
                 "| id | paper | softdob | band | goal | met | unit |",
                 "| `g.missed` | goal not met | 0.6332 | >= 0.6 | >= 0.95 | no | 1 |",
                 "| `g.met` | goal met | 0.98 | [0.95, 1] | [0.95, 1] | yes | 1 |",
                 "| `m.pipe` | \\|\\|tau_hat\\|\\|_inf > 0.05 N | 0 | <= 2 | - | - | count |")
    with open(readme, encoding="utf-8") as f:
        text = f.read()
    if out not in text or not text.endswith("<!-- results-table:end -->\n\nafter\n"):
        sys.exit("results_table_test: FAILED: update did not write render's table between "
                 "the markers\n" + text)
    expect("the untouched table", ["check", readme, full], 0, "all inside their bands")
    expect("the untouched table and the quick run", ["check", readme, full, quick], 0,
           "quick.json has the same ids")
    readme_edits(readme, full, quick)
    run_cases(readme, full_run, quick_run)
    usage_cases(readme, full)
    print("results_table_test: all cases passed")


if __name__ == "__main__":
    main()
