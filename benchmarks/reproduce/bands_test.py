#!/usr/bin/env python3
"""ctest: softdob_reproduce enforces its pass bands (issue 16).

  bands_test.py SOFTDOB_REPRODUCE BANDS.yaml GROUP WORKDIR

Runs `--only=GROUP --quick` (a cheap group) and checks that
  1. with the real band file it exits 0, and results.json marks every claim in_band with no
     violations;
  2. with a copy in which one of the group's quick bands is impossible (below the measured
     value) it exits 1, names that id on stderr, and results.json records the violation
     (in_band false for that id only);
  3. with a copy without that id's entry it exits 1 and stderr says "no band";
  4. malformed copies (lo > hi, a bound that is not a number, no `why`) exit 2 before running,
     naming the file and the field.
  5. --rescore of the real run against the impossible copy exits 1 with the same violation
     and the same values, and against the real file reproduces the run's results.json;
  6. the file follows the band rule of its header for every entry: one with a `goal:` has
     its goal's region inside both bands (reaching the goal passes), and no lower bound of 0
     where the goal lies above 0 (a detector that never fires must fail; unless its why says
     the value was "measured 0", which the band must then hold); one without a goal
     says "no goal" in its `why`. A copy with a band that excludes its goal must be refused.
"""
import json
import math
import os
import re
import subprocess
import sys


def run(binary, bands, group, out):
    cmd = [binary, "--only=" + group, "--quick", "--threads=2", "--out=" + out, "--bands=" + bands]
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p.returncode, p.stderr


def entry_span(lines, claim_id):
    """Line indices [begin, end) of the entry `claim_id:` and its indented fields."""
    begin = next((i for i, l in enumerate(lines) if l.rstrip() == claim_id + ":"), None)
    if begin is None:
        sys.exit("bands_test: no entry '%s:' in the band file" % claim_id)
    end = begin + 1
    while end < len(lines) and (lines[end].startswith(" ") or not lines[end].strip()):
        end += 1
    return begin, end


def edited(lines, claim_id, field, replacement):
    """A copy of the band file with `field:` of claim_id's entry replaced (None: dropped)."""
    begin, end = entry_span(lines, claim_id)
    out = list(lines)
    for i in range(begin + 1, end):
        if re.match(r"\s+%s:" % field, out[i]):
            out[i] = None if replacement is None else "  %s: %s\n" % (field, replacement)
            return [l for l in out if l is not None]
    sys.exit("bands_test: entry '%s' has no field '%s'" % (claim_id, field))


def write(path, lines):
    with open(path, "w", encoding="utf-8") as f:
        f.writelines(lines)
    return path


def expect(cond, msg, stderr=""):
    if not cond:
        sys.stderr.write("bands_test: FAILED: %s\n%s" % (msg, stderr))
        sys.exit(1)
    print("bands_test: ok: %s" % msg)


def parse_entries(lines):
    """{id: {field: text}} of the band file's entries (top-level "ID:" lines, indented fields)."""
    entries, current = {}, None
    for line in lines:
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if not line.startswith(" "):
            current = line.rstrip().rstrip(":")
            entries[current] = {}
        elif current is not None:
            key, _, value = line.strip().partition(":")
            entries[current][key] = value.strip()
    return entries


def interval(text):
    """'[lo, hi]' with .inf / -.inf -> (lo, hi)."""
    lo, hi = [x.strip() for x in text.strip().strip("[]").split(",")]
    num = lambda x: {".inf": math.inf, "-.inf": -math.inf}.get(x, None)
    return tuple(num(x) if num(x) is not None else float(x) for x in (lo, hi))


def rule_violations(lines):
    """Every entry against the rule (item 5 of the module docstring): a list of messages."""
    bad = []
    for cid, e in parse_entries(lines).items():
        if "goal" not in e:
            if "no goal" not in e.get("why", ""):
                bad.append("%s: no goal: field, and its why does not say \"no goal\"" % cid)
            continue
        a, b = interval(e["goal"])
        for kind in ("full", "quick"):
            lo, hi = interval(e[kind])
            if not (lo <= a and b <= hi):
                bad.append("%s: %s band [%g, %g] excludes part of its goal [%g, %g]" % (cid, kind, lo, hi, a, b))
            if a > 0 and lo <= 0 and "measured 0" not in e.get("why", ""):
                bad.append("%s: %s band's lower bound %g <= 0 while the goal starts at %g" % (cid, kind, lo, a))
    return bad


def check_rule(lines, work):
    bad = rule_violations(lines)
    expect(not bad, "every band contains its goal; descriptive entries say 'no goal'",
           "".join(m + "\n" for m in bad))
    # The check's control: a copy whose first goal-bearing band excludes its goal is refused.
    victim = next(cid for cid, e in parse_entries(lines).items() if "goal" in e)
    a, b = interval(parse_entries(lines)[victim]["goal"])
    shrunk = (a + 1.0, a + 1.0) if math.isinf(b) else (b + 1.0, b + 2.0)
    copy = edited(lines, victim, "full", "[%r, %r]" % shrunk)
    expect(any(m.startswith(victim + ": full") for m in rule_violations(copy)),
           "a band that excludes its goal (%s) is reported" % victim)


def main(argv):
    if len(argv) != 5:
        sys.exit(__doc__)
    binary, bands, group, work = argv[1:]
    os.makedirs(work, exist_ok=True)
    lines = open(bands, encoding="utf-8").readlines()
    check_rule(lines, work)

    code, err = run(binary, bands, group, os.path.join(work, "real"))
    expect(code == 0, "the real band file passes (exit %d)" % code, err)
    results = json.load(open(os.path.join(work, "real", "results.json"), encoding="utf-8"))
    expect(results["claims"] and all(c["in_band"] is True for c in results["claims"])
           and results["violations"] == [], "results.json: every claim in_band, no violations")

    # The group's first claim gets an impossible band: below its measured value.
    victim = results["claims"][0]
    value = victim["value"]
    expect(value is not None, "%s has a finite value" % victim["id"])
    below = value - abs(value) - 1.0
    copy = write(os.path.join(work, "impossible.yaml"),
                 edited(lines, victim["id"], "quick", "[-.inf, %.17g]" % below))
    code, err = run(binary, copy, group, os.path.join(work, "impossible"))
    expect(code == 1, "an impossible band exits 1 (exit %d)" % code, err)
    expect(victim["id"] in err and "outside its band" in err, "stderr names " + victim["id"], err)
    res = json.load(open(os.path.join(work, "impossible", "results.json"), encoding="utf-8"))
    flagged = [c["id"] for c in res["claims"] if c["in_band"] is not True]
    expect(flagged == [victim["id"]] and [v["id"] for v in res["violations"]] == [victim["id"]],
           "results.json flags only %s (in_band false, one violation)" % victim["id"])

    # --rescore: the real run's values against the impossible copy give the same violation
    # without running, and against the real file the run's own results.json again.
    real_json = os.path.join(work, "real", "results.json")
    for bands_file, name, want in [(copy, "rescore_impossible", 1), (bands, "rescore_real", 0)]:
        p = subprocess.run([binary, "--rescore=" + real_json, "--out=" + os.path.join(work, name),
                            "--bands=" + bands_file], capture_output=True, text=True)
        expect(p.returncode == want, "--rescore against %s exits %d (exit %d)"
               % (os.path.basename(bands_file), want, p.returncode), p.stderr)
    again = json.load(open(os.path.join(work, "rescore_impossible", "results.json"), encoding="utf-8"))
    expect([v["id"] for v in again["violations"]] == [victim["id"]]
           and [c["value"] for c in again["claims"]] == [c["value"] for c in results["claims"]],
           "--rescore keeps the values and flags only %s" % victim["id"])
    same = json.load(open(os.path.join(work, "rescore_real", "results.json"), encoding="utf-8"))
    expect(same == results, "--rescore against the real file reproduces the run's results.json")

    begin, end = entry_span(lines, victim["id"])
    copy = write(os.path.join(work, "missing.yaml"), lines[:begin] + lines[end:])
    code, err = run(binary, copy, group, os.path.join(work, "missing"))
    expect(code == 1 and victim["id"] in err and "no band" in err,
           "a claim without a band exits 1 (exit %d)" % code, err)

    for name, field, repl, want in [("lo_above_hi", "full", "[1, 0]", ".full"),
                                    ("not_a_number", "quick", "[0, abc]", ".quick[1]"),
                                    ("no_why", "why", None, ".why")]:
        copy = write(os.path.join(work, name + ".yaml"), edited(lines, victim["id"], field, repl))
        code, err = run(binary, copy, group, os.path.join(work, name))
        expect(code == 2 and copy in err and victim["id"] + want in err,
               "malformed (%s) exits 2 naming %s%s (exit %d)" % (name, victim["id"], want, code),
               err)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
