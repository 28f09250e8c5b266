#!/usr/bin/env python3
"""The benchmark tables of docs/benchmarks.md and README.md, generated from Google Benchmark.

  benchmark_tables.py run [--build=DIR] [--json=DIR] [--suites=a,b] [--repetitions=N]
        runs the project's Google Benchmark binaries (DIR/benchmarks/*/..._benchmark;
        default build dir $SOFTDOB_BUILD_DIR or build/), writes each suite's JSON into
        --json (default out/benchmarks/), then does `update` from it. A few minutes on 2
        cores; the timings are only as quiet as the machine (the load is recorded).
  benchmark_tables.py update [--json=DIR]
        rewrites docs/benchmarks.md from the JSON files in DIR and copies its generated
        block into README.md (between the markers below). Needs every suite's JSON.
  benchmark_tables.py check
        exit 1 unless README.md's block equals docs/benchmarks.md's (compares the two
        files only; runs nothing: ctest runs this).

The generated block sits between the lines "<!-- benchmarks:begin -->" and
"<!-- benchmarks:end -->" in both files; docs/benchmarks.md also lists every benchmark
(CPU and wall time, repetitions, counters) below its block. Every number is a median over
the repetitions (--benchmark_repetitions, aggregates only); the CPU time is that of the
benchmark's own thread (worker threads the code starts are not in it: see the wall time).
"""
import argparse
import datetime
import difflib
import json
import os
import platform
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
README = os.path.join(ROOT, "README.md")
DOC = os.path.join(ROOT, "docs", "benchmarks.md")
BEGIN = "<!-- benchmarks:begin -->"
END = "<!-- benchmarks:end -->"

# name, binary under the build dir, repetitions, extra environment, what it measures.
SUITES = [
    ("estimation", "benchmarks/estimation/estimation_benchmark", 5, {},
     "observer updates (eqs. 11, 12) and the Cartesian map"),
    ("problems", "benchmarks/problems/problems_benchmark", 5, {},
     "PCC kinematics and dynamics terms"),
    ("identification", "benchmarks/identification/identification_benchmark", 3, {},
     "softdob_identify's statics and damping fits"),
    # softdob_learn's allocator settings (no heap trimming between L-BFGS steps; see
    # benchmarks/learning/README.md): without them the N = 2000 evaluation varies 3x.
    ("learning", "benchmarks/learning/learning_benchmark", 3,
     {"MALLOC_MMAP_THRESHOLD_": "33554432", "MALLOC_TRIM_THRESHOLD_": "268435456"},
     "Gaussian processes: likelihood, appends, predictions"),
]
SUITE_NAMES = [s[0] for s in SUITES]


def die(msg):
    print("benchmark_tables.py: " + msg, file=sys.stderr)
    sys.exit(1)


# ---- reading Google Benchmark JSON -------------------------------------------------------

UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


class Result:
    """One benchmark's medians (CPU and wall time in ns) and counters."""

    def __init__(self, entry):
        scale = UNIT_NS[entry.get("time_unit", "ns")]
        self.name = entry["run_name"]
        self.cpu = entry["cpu_time"] * scale
        self.wall = entry["real_time"] * scale
        self.repetitions = entry.get("repetitions", 1)
        skip = {"name", "family_index", "per_family_instance_index", "run_name", "run_type",
                "repetitions", "repetition_index", "threads", "aggregate_name",
                "aggregate_unit", "iterations", "real_time", "cpu_time", "time_unit",
                "items_per_second", "bytes_per_second", "label", "error_occurred",
                "error_message"}
        self.counters = {k: v for k, v in entry.items() if k not in skip}


def load_suite(path):
    """context, {run_name: Result}: the median aggregate of each benchmark (its only
    iteration run when it ran without repetitions)."""
    with open(path) as f:
        data = json.load(f)
    results = {}
    for e in data.get("benchmarks", []):
        if e.get("error_occurred"):
            die("%s: %s failed: %s" % (path, e.get("name"), e.get("error_message")))
        e = dict(e, run_name=e.get("run_name", e["name"]))
        if e.get("run_type") == "aggregate":
            if e.get("aggregate_name") == "median":
                results[e["run_name"]] = Result(e)
        elif e["run_name"] not in results:  # no repetitions: the iteration run itself
            results[e["run_name"]] = Result(e)
    return data.get("context", {}), results


def base_name(name):
    """Drops Google Benchmark's "/real_time", "/iterations:1" suffixes."""
    return re.sub(r"/(real_time|iterations:\d+)", "", name)


def lookup(results, name):
    for key, r in results.items():
        if base_name(key) == name:
            return r
    return None


# ---- formatting --------------------------------------------------------------------------


def fmt_time(ns):
    """3 significant digits in ns, us, ms or s (whichever puts the value in [1, 1000))."""
    if ns is None:
        return "-"
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("us", 1e3)):
        if ns >= scale:
            return "%s %s" % (sig3(ns / scale), unit)
    return "%s ns" % sig3(ns)


def sig3(v):
    if v >= 100:
        return "%.0f" % v
    if v >= 10:
        return "%.1f" % v
    return "%.2f" % v


def cpu(results, name):
    r = lookup(results, name)
    return fmt_time(r.cpu) if r else "-"


def wall(results, name):
    r = lookup(results, name)
    return fmt_time(r.wall) if r else "-"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(row) + " |" for row in rows]
    return out


def reps(results):
    counts = sorted({r.repetitions for r in results.values()})
    return "/".join(str(c) for c in counts)


def load_text(context):
    la = context.get("load_avg")
    return "load %.1f" % la[0] if la else "load unknown"


# ---- the tables --------------------------------------------------------------------------


def estimation_tables(res):
    rows = []
    for n in (3, 6, 12, 30):
        r = lookup(res, "BM_UpdateConstantGain/%d" % n)
        nq = int(r.counters.get("nq", 2 * n)) if r else 2 * n
        rows.append(["%d (%d)" % (n, nq), cpu(res, "BM_UpdateConstantGain/%d" % n),
                     cpu(res, "BM_UpdateVariableGain/%d" % n), cpu(res, "BM_CartesianMap/%d" % n)])
    lines = ["Observer update and Cartesian map (`estimation_benchmark`), CPU time per call:", ""]
    lines += table(["n segments (nq)", "eq. (11) update", "eq. (12) update", "Cartesian map"], rows)
    r3, r30 = lookup(res, "BM_UpdateVariableGain/3"), lookup(res, "BM_UpdateVariableGain/30")
    if r3 and r30:
        lines += ["", "An eq. (12) update at n = 30 costs %.1fx one at n = 3; a 100 Hz stream at "
                  "n = 30 uses %.2f %% of a core." % (r30.cpu / r3.cpu, r30.cpu * 100 / 1e9 * 100)]
    return lines


def problems_tables(res):
    cols = [("kinematics", "BM_Kinematics"), ("tip Jacobian", "BM_TipJacobian"),
            ("B", "BM_MassMatrix"), ("G", "BM_Gravity"), ("C qd", "BM_Coriolis"),
            ("B, C qd, G, A together", "BM_DynamicsTerms"),
            ("forward dynamics", "BM_ForwardDynamics")]
    rows = [[str(n)] + [cpu(res, "ModelFixture/%s/%d" % (b, n)) for _, b in cols]
            for n in (3, 6, 12, 24)]
    lines = ["PCC dynamics (`problems_benchmark`), CPU time per call:", ""]
    lines += table(["n segments"] + [c for c, _ in cols], rows)
    return lines


def identification_tables(res):
    runs = [
        ("statics (per-segment stiffness)", "BM_IdentifyArm60s/statics"),
        ("statics + damping, defaults (3 s windows, 5 time constants), 1 thread",
         "BM_IdentifyArm60s/with_damping_default_1thread"),
        ("the same, 2 threads", "BM_IdentifyArm60s/with_damping_default_2threads"),
        ("statics + damping, 8 time constants, 2 RK4 substeps, 1 thread",
         "BM_IdentifyArm60s/with_damping_8taus_2substeps_1thread"),
        ("statics + damping, 1 s windows, 1 thread",
         "BM_IdentifyArm60s/with_damping_window1s_1thread"),
        ("one 10-sample shooting block: residuals", "BM_ShootingBlock/residuals"),
        ("the same with its Jacobians", "BM_ShootingBlock/jacobians"),
    ]
    rows = []
    for what, name in runs:
        r = lookup(res, name)
        err = r.counters.get("damping_max_rel_err") if r else None
        rows.append([what, cpu(res, name), wall(res, name),
                     "%.1f %%" % (100 * err) if err is not None else ""])
    lines = ["Identification (`identification_benchmark`): 60 s of 100 Hz logs of the paper's "
             "arm (9 coordinates, 20 pressure steps, 0.1 mm noise) from half the stiffness and "
             "D = 250 N s/m; the damping runs are single iterations:", ""]
    lines += table(["run", "CPU", "wall", "worst damping error"], rows)
    return lines


def learning_tables(res):
    rows = []
    for n in (500, 1000, 2000, 4000):
        one = "BM_LmlAndGradient/N:%d/threads:1" % n
        two = "BM_LmlAndGradient/N:%d/threads:2" % n
        rows.append([str(n), cpu(res, one), wall(res, one), wall(res, two),
                     wall(res, "BM_LmlValue/%d" % n)])
    lines = ["Gaussian processes (`learning_benchmark`, with `softdob_learn`'s malloc settings): "
             "log marginal likelihood (LML) of an ARD SE GP, constant mean, d = 6:", ""]
    lines += table(["N", "LML + gradient, CPU", "LML + gradient, wall", "the same, 2 threads, wall",
                    "LML value only, wall"], rows)
    ops = [("one exact append at N = 1000 (bordered Cholesky)", "BM_ExactAppend/1000"),
           ("the same for 6 outputs", "BM_MultiOutputAppend/1000"),
           ("sparse (VFE, M = 256) prediction, mean and variance, 6 outputs",
            "BM_SparsePredict6Outputs/256"),
           ("exact prediction at N = 4000, 6 outputs", "BM_ExactPredict6Outputs/4000"),
           ("VFE bound + gradient, N = 4000, M = 256", "BM_VfeBoundAndGradient/256")]
    lines += [""] + table(["operation", "CPU", "wall"],
                          [[w, cpu(res, n), wall(res, n)] for w, n in ops])
    return lines


TABLES = {"estimation": estimation_tables, "problems": problems_tables,
          "identification": identification_tables, "learning": learning_tables}


def conditions(contexts, results):
    first = contexts[SUITE_NAMES[0]]
    dates = sorted(c.get("date", "")[:16].replace("T", " ") for c in contexts.values())
    commits = {n: contexts[n].get("softdob_commit") for n in SUITE_NAMES}
    commit = first.get("softdob_commit")
    if len(set(commits.values())) > 1:  # suites re-run separately (run --suites=...)
        commit = ", ".join("%s `%s`" % (n, c) for n, c in commits.items())
        commit = commit.replace("`", "")
    return ("Generated by `scripts/benchmark_tables.py run`%s, %s to %s UTC, %s CPUs at %s MHz; "
            "load average at the start of each suite: %s; repetitions: %s. Every time is the "
            "median over the repetitions; CPU time is the benchmark thread's, wall time what a "
            "caller waits (more than the CPU time on a loaded machine)."
            % (" at `%s`" % commit if commit else "", dates[0], dates[-1],
               first.get("num_cpus", "?"), first.get("mhz_per_cpu", "?"),
               ", ".join("%s %s" % (n, load_text(contexts[n])[5:]) for n in SUITE_NAMES),
               ", ".join("%s %s" % (n, reps(results[n])) for n in SUITE_NAMES)))


def generated_block(contexts, results):
    lines = [BEGIN, conditions(contexts, results)]
    for name in SUITE_NAMES:
        lines += [""] + TABLES[name](results[name])
    lines.append(END)
    return "\n".join(lines) + "\n"


def full_listing(results):
    lines = ["## Every benchmark", "",
             "Medians over the repetitions; counters as the benchmark reports them.", ""]
    for name, binary, _, _, what in SUITES:
        lines += ["### `%s` (%s)" % (os.path.basename(binary), what), ""]
        rows = []
        for key, r in results[name].items():
            counters = ", ".join("%s = %.4g" % (k, v) for k, v in sorted(r.counters.items())
                                 if isinstance(v, (int, float)))
            rows.append(["`%s`" % key, fmt_time(r.cpu), fmt_time(r.wall), str(r.repetitions),
                         counters])
        lines += table(["benchmark", "CPU", "wall", "repetitions", "counters"], rows)
        lines.append("")
    return lines


def doc_text(contexts, results):
    head = [
        "# Benchmarks",
        "",
        "The Google Benchmark suites of `benchmarks/` (problems, learning, identification,",
        "estimation), run by `scripts/benchmark_tables.py run`, which writes this file and the",
        "same tables into README.md's Benchmarks section. Do not edit the tables by hand:",
        "",
        "```sh",
        "scripts/build.sh estimation_benchmark problems_benchmark identification_benchmark learning_benchmark",
        "python3 scripts/benchmark_tables.py run      # all four suites, then update",
        "python3 scripts/benchmark_tables.py update   # again from out/benchmarks/*.json",
        "python3 scripts/benchmark_tables.py check    # README.md's block = this file's (ctest)",
        "```",
        "",
        "Each suite's command: `BINARY --benchmark_repetitions=R "
        "--benchmark_report_aggregates_only=true --benchmark_format=json` (R as below;",
        "`learning_benchmark` with `MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=268435456`).",
        "",
        "",
    ]
    return "\n".join(head) + generated_block(contexts, results) + "\n" + "\n".join(full_listing(results))


# ---- the README block --------------------------------------------------------------------


def block(text, path):
    if text.count(BEGIN) != 1 or text.count(END) != 1:
        die("%s: needs exactly one %s and one %s" % (path, BEGIN, END))
    start = text.index(BEGIN)
    end = text.index(END) + len(END)
    if end < start:
        die("%s: %s before %s" % (path, END, BEGIN))
    return start, end


def read(path):
    with open(path) as f:
        return f.read()


def write_readme_block(new_block):
    text = read(README)
    start, end = block(text, README)
    updated = text[:start] + new_block.rstrip("\n") + text[end:]
    if updated != text:
        with open(README, "w") as f:
            f.write(updated)


def check():
    readme, doc = read(README), read(DOC)
    rs, re_ = block(readme, README)
    ds, de = block(doc, DOC)
    a, b = doc[ds:de], readme[rs:re_]
    if a != b:
        sys.stdout.writelines(difflib.unified_diff(
            a.splitlines(True), b.splitlines(True), "docs/benchmarks.md", "README.md"))
        die("README.md's benchmark tables differ from docs/benchmarks.md's: run "
            "`python3 scripts/benchmark_tables.py update` (or `run`)")
    print("benchmark_tables.py: README.md's benchmark tables equal docs/benchmarks.md's")


# ---- running -----------------------------------------------------------------------------


def git_commit():
    try:
        sha = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return sha + (" (work tree modified)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return None


def run(build, json_dir, suites, repetitions):
    os.makedirs(json_dir, exist_ok=True)
    commit = git_commit()
    for name, binary, reps_default, env, _ in SUITES:
        if name not in suites:
            continue
        path = os.path.join(build, binary)
        if not os.access(path, os.X_OK):
            die("%s not built (scripts/build.sh %s)" % (path, os.path.basename(binary)))
        out = os.path.join(json_dir, name + ".json")
        cmd = [path, "--benchmark_repetitions=%d" % (repetitions or reps_default),
               "--benchmark_report_aggregates_only=true", "--benchmark_format=json",
               "--benchmark_out_format=json", "--benchmark_out=" + out]
        print("benchmark_tables.py: %s" % " ".join(cmd), file=sys.stderr)
        subprocess.run(cmd, env=dict(os.environ, **env), check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            data = json.load(f)
        data["context"]["softdob_commit"] = commit
        data["context"]["softdob_cpu"] = platform.processor() or platform.machine()
        with open(out, "w") as f:
            json.dump(data, f, indent=1)


def update(json_dir):
    contexts, results = {}, {}
    for name in SUITE_NAMES:
        path = os.path.join(json_dir, name + ".json")
        if not os.path.exists(path):
            die("%s missing (benchmark_tables.py run --suites=%s)" % (path, name))
        contexts[name], results[name] = load_suite(path)
    text = doc_text(contexts, results)
    os.makedirs(os.path.dirname(DOC), exist_ok=True)
    with open(DOC, "w") as f:
        f.write(text)
    ds, de = block(text, DOC)
    write_readme_block(text[ds:de])
    print("benchmark_tables.py: wrote %s and README.md's block" % os.path.relpath(DOC, ROOT))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("mode", choices=["run", "update", "check"])
    p.add_argument("--build", default=os.environ.get("SOFTDOB_BUILD_DIR", os.path.join(ROOT, "build")))
    p.add_argument("--json", default=os.path.join(ROOT, "out", "benchmarks"))
    p.add_argument("--suites", default=",".join(SUITE_NAMES))
    p.add_argument("--repetitions", type=int, default=0, help="0: each suite's default")
    a = p.parse_args()
    if a.mode == "check":
        check()
        return
    if a.mode == "run":
        suites = a.suites.split(",")
        for s in suites:
            if s not in SUITE_NAMES:
                die("unknown suite %s (suites: %s)" % (s, ", ".join(SUITE_NAMES)))
        run(a.build, a.json, suites, a.repetitions)
    update(a.json)


if __name__ == "__main__":
    main()
