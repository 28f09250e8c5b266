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
"""
import json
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


def main(argv):
    if len(argv) != 5:
        sys.exit(__doc__)
    binary, bands, group, work = argv[1:]
    os.makedirs(work, exist_ok=True)
    lines = open(bands, encoding="utf-8").readlines()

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
