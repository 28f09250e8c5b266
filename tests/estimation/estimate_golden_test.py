#!/usr/bin/env python3
"""Golden-output test of softdob_estimate: the CLI's outputs on fixed inputs are those the
pre-refactor binary (commit d37f858) wrote.

  estimate_golden_test.py SOFTDOB_ESTIMATE [DATA_DIR] [--work=DIR] [--update]

DATA_DIR (default tests/data/estimate_golden next to this file) holds the inputs (cut from
the demo's twin logs by make_inputs.py, see its docstring) and expected/<config>/ the
golden outputs. Every configuration below is one softdob_estimate run (--plots=false) into
a fresh folder; its events.csv, summary.json, covariance.json, estimate.csv and, with
localisation, posterior.csv (each event's posterior cells) and localisation_history.csv
(each event's provisional, refined and final localisations) are compared with the golden
files:
  - CSV: the same header, the same number of rows, every field equal: numbers within
    REL_TOL relative, anything else as text. estimate.csv is stored thinned to keep the
    repository small: every 10th data row (rows 0, 10, 20, ...) plus the last one; the fresh
    file is thinned the same way, and its full row count is checked against summary.json's
    "rows".
  - JSON: the same keys, the same types, numbers within REL_TOL relative, the rest equal.
    summary.json is stored without wall_seconds (timing) and without the fields that are
    file paths (model, log, gp, gains_file, detection.covariance_file,
    detection.calibration.log, contacts.file), which depend on where the repository is.
Why a tolerance and not byte equality: the GP's dense kernels are chosen by CPU at run
time (learning/, SSE2, AVX2 + FMA or AVX-512; SOFTDOB_DENSE_ISA), so another CPU may
round the last bits differently. On the machine that wrote the goldens the test reports 0
differing fields (it prints the count of fields that differ at all, and of those beyond the
tolerance; only the latter fail). Every field is compared, rejected samples' rows included
(they hold the last accepted sample's forces; before the Estimator they were mapped at the
non-finite posture, undefined, and the goldens of variable_rejected were rewritten then).

Exit 0 when every configuration matches; 1 with the config, file, row and column of the
first differences otherwise; 2 on bad usage.

Besides the comparison, every golden (and every fresh output) is checked against values
derived here from the inputs alone, not by the code under test (independent_checks): the
observer's output equation of eq. (3), tau_hat = gamma D (q - qhat), on every stored row (q
from the log, D from the model file; gamma = gamma0 and correction 1 for the constant gain);
and for the log with ground truth summary.json's contact time, row count, final estimate
and steady-state errors recomputed from the log's tau_ext and f_ext; for the rejected-sample
log the count of rejected rows. A golden rewritten by a wrong implementation (another
output equation, D or gamma dropped, a metric on the wrong row) fails these even though it
equals the binary's output.

--update rewrites expected/ from the binary given. Use it only when a change of outputs is
intended, and say so (and why) in the commit that changes the goldens.

The configurations together take every path of the CLI's estimation loop: the learned,
constant, variable and gain-schedule (+ GP) observers; detection from a calibration log and
from a covariance file, and none; one contact point and every segment tip; foh and zoh;
truncated and damped pseudo-inverse; localisation on and off; rejected samples (at the
first row: Reset again; later: Update fails); the progress lines; a log with tau_ext ground
truth (the error metrics of summary.json); an event still open at the end of the log.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

REL_TOL = 1e-12
THIN = 10  # estimate.csv: every THIN-th row plus the last
MAX_REPORTED = 10  # differences printed per file
PATH_KEYS = {("model",), ("log",), ("gp",), ("gains_file",), ("wall_seconds",),
             ("detection", "covariance_file"), ("detection", "calibration", "log"),
             ("contacts", "file")}

# name -> arguments ({D}: data folder, {E}: expected folder). Order matters for --update:
# constant_tips_cov reads learned_pole's golden covariance.json.
CONFIGS = [
    # (a) The demo's step 5 (learned observer, eq. 14) on the pole and table logs.
    ("learned_pole",
     "--model={D}/model.yaml --log={D}/pole.csv --observer=learned --gamma0=0.5 "
     "--gp={D}/gp.yaml --gp_input=u --point=3:1 --calibration_log={D}/cal.csv --calibration_motion=false"),
    ("learned_table",
     "--model={D}/model.yaml --log={D}/table.csv --observer=learned --gamma0=0.5 "
     "--gp={D}/gp.yaml --gp_input=u --point=3:1 --calibration_log={D}/cal.csv --calibration_motion=false"),
    # (b) The demo's tuned run: the gain schedule of softdob_tune plus the GP correction.
    ("tuned_gp_pole",
     "--model={D}/model.yaml --log={D}/pole.csv --gains={D}/gains.yaml --gp={D}/gp.yaml "
     "--gp_input=u --point=3:1 --calibration_log={D}/cal.csv --calibration_motion=false"),
    # (c) Constant gain, every segment tip, a covariance file, zoh, damped pseudo-inverse,
    # non-default detector settings.
    ("constant_tips_cov",
     "--model={D}/model.yaml --log={D}/pole.csv --observer=constant --gamma0=2 "
     "--covariance={E}/learned_pole/covariance.json --hold=zoh --pinv=damped "
     "--pinv_damping=1e-2 --false_alarm_rate=0.001 --release_rate=0.3 --min_duration=0.1 "
     "--min_off_duration=0.3"),
    # (d) Variable gain (eq. 12) without detection, a mid-segment point, truncated pinv
    # with a non-default cut-off.
    ("variable_table",
     "--model={D}/model.yaml --log={D}/table.csv --observer=variable --gamma0=5 --p=8 "
     "--weight=3 --point=2:0.5 --pinv_tol=5e-2"),
    # (e) The learned observer without localisation (events.csv without its columns),
    # calibration with non-default settle time and u tolerance.
    ("learned_nolocalise",
     "--model={D}/model.yaml --log={D}/pole.csv --observer=learned --gamma0=0.5 "
     "--gp={D}/gp.yaml --gp_input=u --point=3:1 --calibration_log={D}/cal.csv --calibration_motion=false "
     "--localise=false --calibration_settle=6 --calibration_u_tolerance=5"),
    # Rejected samples (q0 = 1e200 at rows 0 and 50), every tip, progress lines.
    ("variable_rejected",
     "--model={D}/model.yaml --log={D}/rejected.csv --observer=variable --gamma0=2 "
     "--progress_rows=30"),
    # Ground truth (tau_ext, f_ext): summary.json's error metrics, on the paper's
    # simulation 2 (6 DOF model).
    ("variable_sim2_truth",
     "--model={D}/sim2_model.yaml --log={D}/sim2.csv --observer=variable --point=2:0.5"),
]
FILES = ["estimate.csv", "events.csv", "summary.json", "covariance.json", "posterior.csv",
         "localisation_history.csv"]


def numeric(s):
    try:
        v = float(s)
    except ValueError:
        return None
    return v


def close(a, b):
    if a == b:
        return True
    if math.isnan(a) and math.isnan(b):
        return True
    return abs(a - b) <= REL_TOL * max(abs(a), abs(b))


class Diffs:
    """Counts compared fields, fields differing at all, fields beyond the tolerance."""

    def __init__(self):
        self.fields = 0
        self.differing = 0
        self.failing = 0
        self.messages = []

    def fail(self, where, text):
        self.failing += 1
        self.messages.append(f"{where}: {text}")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def thin(rows):
    keep = [r for i, r in enumerate(rows) if i % THIN == 0]
    if rows and (len(rows) - 1) % THIN != 0:
        keep.append(rows[-1])
    return keep


def thinned_index(i, n):
    """Row number in the full file of row i of its thinned copy (n rows in the full file)."""
    return i * THIN if i * THIN < n else n - 1


def compare_csv(where, got_path, exp_path, diffs, full_rows=None):
    gh, gr = read_csv(got_path)
    eh, er = read_csv(exp_path)
    if gh != eh:
        missing = [c for c in eh if c not in gh]
        extra = [c for c in gh if c not in eh]
        diffs.fail(where, f"header differs: missing columns {missing}, extra {extra}"
                   + ("" if missing or extra else f" (order: {gh} vs {eh})"))
        return
    if full_rows is not None:
        gr = thin(gr)
    if len(gr) != len(er):
        diffs.fail(where, f"{len(gr)} data rows, expected {len(er)}")
    for i, (g, e) in enumerate(zip(gr, er)):
        row = f"data row {thinned_index(i, full_rows) if full_rows else i}"
        if len(g) != len(e):
            diffs.fail(where, f"{row}: {len(g)} fields, expected {len(e)}")
            continue
        for col, a, b in zip(eh, g, e):
            diffs.fields += 1
            if a == b:
                continue
            va, vb = numeric(a), numeric(b)
            if va is not None and vb is not None and va == vb:
                continue  # same number, other text
            diffs.differing += 1
            if va is None or vb is None or not close(va, vb):
                diffs.fail(where, f"{row} (t = {g[0]}), column {col}: {a}, expected {b}")


def strip_paths(j, prefix=()):
    if isinstance(j, dict):
        return {k: strip_paths(v, prefix + (k,)) for k, v in j.items()
                if prefix + (k,) not in PATH_KEYS}
    return j


def kind(v):
    if isinstance(v, bool):
        return "boolean"
    if isinstance(v, (int, float)):
        return "number"
    if v is None:
        return "null"
    return type(v).__name__


def compare_json(where, got, exp, diffs, path="$"):
    if kind(got) != kind(exp):
        diffs.fail(where, f"{path}: {kind(got)} {json.dumps(got)[:80]}, expected {kind(exp)} "
                   f"{json.dumps(exp)[:80]}")
        return
    if isinstance(exp, dict):
        for k in sorted(set(exp) - set(got)):
            diffs.fail(where, f"{path}.{k}: missing")
        for k in sorted(set(got) - set(exp)):
            diffs.fail(where, f"{path}.{k}: not expected")
        for k in sorted(set(exp) & set(got)):
            compare_json(where, got[k], exp[k], diffs, f"{path}.{k}")
    elif isinstance(exp, list):
        if len(got) != len(exp):
            diffs.fail(where, f"{path}: {len(got)} elements, expected {len(exp)}")
        for i, (g, e) in enumerate(zip(got, exp)):
            compare_json(where, g, e, diffs, f"{path}[{i}]")
    else:
        diffs.fields += 1
        if got == exp:
            return
        diffs.differing += 1
        if kind(exp) != "number" or not close(float(got), float(exp)):
            diffs.fail(where, f"{path}: {json.dumps(got)}, expected {json.dumps(exp)}")


def run(binary, name, args, data, expected, out):
    if os.path.exists(out):
        shutil.rmtree(out)
    cmd = [binary] + args.format(D=data, E=expected).split() + [f"--out={out}", "--plots=false"]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL {name}: exit {p.returncode}\n  {' '.join(cmd)}\n{p.stderr[-2000:]}")
    return cmd


def write_golden(name, out, dest):
    os.makedirs(dest, exist_ok=True)
    for f in os.listdir(dest):
        os.remove(os.path.join(dest, f))
    for f in FILES:
        src = os.path.join(out, f)
        if not os.path.exists(src):
            continue
        if f == "estimate.csv":
            header, rows = read_csv(src)
            with open(os.path.join(dest, f), "w", newline="") as o:
                w = csv.writer(o, lineterminator="\n")
                w.writerow(header)
                w.writerows(thin(rows))
        elif f == "summary.json":
            with open(src) as i:
                j = strip_paths(json.load(i))
            with open(os.path.join(dest, f), "w") as o:
                o.write(json.dumps(j, indent=2) + "\n")
        else:
            shutil.copyfile(src, os.path.join(dest, f))
    print(f"updated {dest}: {sorted(os.listdir(dest))}")


def check(name, out, dest):
    diffs = Diffs()
    for f in FILES:
        got, exp = os.path.join(out, f), os.path.join(dest, f)
        where = f"{name}/{f}"
        if os.path.exists(exp) != os.path.exists(got):
            diffs.fail(where, "written but not expected" if os.path.exists(got)
                       else "expected but not written")
            continue
        if not os.path.exists(exp):
            continue
        if f.endswith(".csv"):
            rows = None
            if f == "estimate.csv":
                with open(os.path.join(out, "summary.json")) as i:
                    rows = json.load(i)["rows"]
                with open(got) as i:
                    n = sum(1 for _ in i) - 1
                if n != rows:
                    diffs.fail(where, f"{n} data rows, summary.json says {rows}")
            compare_csv(where, got, exp, diffs, rows)
        else:
            with open(got) as i:
                g = json.load(i)
            with open(exp) as i:
                e = json.load(i)
            if f == "summary.json":
                g = strip_paths(g)
            compare_json(where, g, e, diffs)
    return diffs


# ---------------------------------------------------------------- independent checks
# config -> the (log, model) files of its inputs; CONSTANT_GAMMA: the configs of the constant
# gain, with their gamma0.
INPUTS = {
    "learned_pole": ("pole.csv", "model.yaml"), "learned_table": ("table.csv", "model.yaml"),
    "tuned_gp_pole": ("pole.csv", "model.yaml"), "constant_tips_cov": ("pole.csv", "model.yaml"),
    "variable_table": ("table.csv", "model.yaml"), "learned_nolocalise": ("pole.csv", "model.yaml"),
    "variable_rejected": ("rejected.csv", "model.yaml"),
    "variable_sim2_truth": ("sim2.csv", "sim2_model.yaml"),
}
CONSTANT_GAMMA = {"constant_tips_cov": 2.0}
# tau_hat = gamma D (q - qhat) recomputed from the 17-digit text (which round-trips the
# doubles) differs from the golden's by rounding in the subtraction and two products:
# measured at most 2.8e-16 of gamma D (|q| + |qhat|) over every stored row of the 8 goldens.
# 1e-12 of it leaves a factor 3500; a D or gamma off by a fraction e fails wherever
# e |q - qhat| > 1e-12 (|q| + |qhat|), i.e. on almost every row for e >= 1e-9.
OUTPUT_EQUATION_TOL = 1e-12


def damping_diagonal(model_path):
    """The damping's diagonal from the model file (its `damping: diagonal: [...]` lines, as
    the goldens' models write it; any other form is a failure of this test, not a skip)."""
    with open(model_path) as f:
        lines = f.read().splitlines()
    for i, line in enumerate(lines):
        if line.startswith("damping:") and i + 1 < len(lines) and "diagonal:" in lines[i + 1]:
            return [float(v) for v in lines[i + 1].split("[", 1)[1].split("]")[0].split(",")]
    raise ValueError(f"{model_path}: no 'damping:' with 'diagonal: [...]' on the next line")


def table(rows, header):
    return [{c: float(v) for c, v in zip(header, r)} for r in rows]


def log_rows_of(rows, n_log, thinned):
    """The log's data row of each estimate row (the stored goldens keep every THIN-th)."""
    return [thinned_index(i, n_log) if thinned else i for i in range(len(rows))]


def check_output_equation(where, est, log, log_index, damping, gamma0, diffs):
    nq = len(damping)
    for row, k in zip(est, log_index):
        if row["status"] != 0:
            continue  # a rejected sample holds the last accepted estimate
        q = log[k]
        if abs(row["t"] - q["t"]) > 0:
            diffs.fail(where, f"row at t = {row['t']} is not the log's row {k} (t = {q['t']})")
            return
        gamma = row["gamma"]
        if gamma0 is not None and (gamma != gamma0 or row["correction"] != 1.0):
            diffs.fail(where, f"t = {row['t']}: gamma {gamma}, correction {row['correction']}; "
                       f"the constant gain is {gamma0}, 1")
        for a in range(nq):
            qa, qh = q[f"q{a}"], row[f"qhat{a}"]
            want = gamma * damping[a] * (qa - qh)
            diffs.fields += 1
            if abs(row[f"tau_hat{a}"] - want) > OUTPUT_EQUATION_TOL * gamma * damping[a] * (abs(qa) + abs(qh)):
                diffs.fail(where, f"t = {row['t']}: tau_hat{a} = {row[f'tau_hat{a}']}, but gamma D (q - qhat) "
                           f"= {want} (eq. (3)'s output equation)")


def check_truth_metrics(where, summary, est, log, diffs):
    """summary.json's ground-truth figures from the log's tau_ext and f_ext (estimate_metrics.h:
    contact time = first t with some |tau_ext| > 1e-12; steady-state error = max |tau_hat -
    tau_ext| at the last row, relative: over max |tau_ext| there; f_error_final = |f_hat -
    f_ext| at the last row)."""
    nq = sum(1 for c in est[0] if c.startswith("tau_hat") and c[7:].isdigit())
    last, truth = est[-1], log[-1]
    tau_ext = [truth[f"tau_ext{a}"] for a in range(nq)]
    tau_hat = [last[f"tau_hat{a}"] for a in range(nq)]
    err = max(abs(h - e) for h, e in zip(tau_hat, tau_ext))
    contact = next(r["t"] for r in log if max(abs(r[f"tau_ext{a}"]) for a in range(nq)) > 1e-12)
    f_err = math.sqrt(sum((last[f"f_hat{i}"] - truth[f"f_ext{i}"]) ** 2 for i in range(3)))
    want = {"rows": len(log), "contact_time_s": contact, "t_final_s": truth["t"],
            "steady_state_error_N": err,
            "steady_state_error_relative": err / max(abs(e) for e in tau_ext),
            "f_error_final_N": f_err}
    for key, value in want.items():
        diffs.fields += 1
        if not close(float(summary[key]), value) and abs(summary[key] - value) > 1e-15:
            diffs.fail(where, f"summary.json {key} = {summary[key]}, from the log {value}")
    for a in range(nq):
        diffs.fields += 1
        if summary["tau_hat_final_N"][a] != tau_hat[a]:
            diffs.fail(where, f"summary.json tau_hat_final_N[{a}] = {summary['tau_hat_final_N'][a]}, "
                       f"the last row's {tau_hat[a]}")


def independent_checks(name, est_path, summary_path, data, thinned):
    """The checks of the docstring on one configuration's estimate.csv and summary.json."""
    diffs = Diffs()
    where = f"{name} ({'golden' if thinned else 'fresh'}, independent)"
    log_name, model_name = INPUTS[name]
    lh, lr = read_csv(os.path.join(data, log_name))
    log = table(lr, lh)
    eh, er = read_csv(est_path)
    est = table(er, eh)
    with open(summary_path) as f:
        summary = json.load(f)
    check_output_equation(where, est, log, log_rows_of(est, len(log), thinned),
                          damping_diagonal(os.path.join(data, model_name)),
                          CONSTANT_GAMMA.get(name), diffs)
    if "tau_ext0" in lh:
        check_truth_metrics(where, summary, est, log, diffs)
    if name == "variable_rejected":  # its rows with q0 = 1e200 (make_inputs.py)
        diffs.fields += 1
        rejected = sum(1 for r in log if r["q0"] == 1e200)
        if summary["rejected_samples"] != rejected or rejected != 2:
            diffs.fail(where, f"summary.json rejected_samples = {summary['rejected_samples']}, "
                       f"the log has {rejected} rows with q0 = 1e200 (2 by make_inputs.py)")
    return diffs


def run_independent_checks(name, out, dest):
    """On the golden (thinned) and on the fresh output (every row); returns Diffs."""
    data = os.path.dirname(os.path.dirname(dest))
    total = Diffs()
    for folder, thinned in ((dest, True), (out, False)):
        d = independent_checks(name, os.path.join(folder, "estimate.csv"),
                               os.path.join(folder, "summary.json"), data, thinned)
        total.fields += d.fields
        total.failing += d.failing
        total.messages += d.messages
    return total


def main(argv):
    update = "--update" in argv
    work = None
    pos = []
    for a in argv[1:]:
        if a == "--update":
            continue
        if a.startswith("--work="):
            work = a[len("--work="):]
        elif a.startswith("--"):
            sys.exit(f"usage: {argv[0]} SOFTDOB_ESTIMATE [DATA_DIR] [--work=DIR] [--update]"
                     f" (unknown option {a})")
        else:
            pos.append(a)
    if not 1 <= len(pos) <= 2:
        print(__doc__, file=sys.stderr)
        return 2
    binary = os.path.abspath(pos[0])
    here = os.path.dirname(os.path.abspath(__file__))
    data = os.path.abspath(pos[1] if len(pos) > 1
                           else os.path.join(here, "..", "data", "estimate_golden"))
    expected = os.path.join(data, "expected")
    tmp = None
    if work is None:
        tmp = tempfile.mkdtemp(prefix="softdob_estimate_golden_")
        work = tmp
    os.makedirs(work, exist_ok=True)
    total = Diffs()
    failed = []
    try:
        for name, args in CONFIGS:
            out = os.path.join(work, name)
            run(binary, name, args, data, expected, out)
            if update:
                write_golden(name, out, os.path.join(expected, name))
            d = run_independent_checks(name, out, os.path.join(expected, name))
            if not update:
                c = check(name, out, os.path.join(expected, name))
                d.fields += c.fields
                d.differing += c.differing
                d.failing += c.failing
                d.messages += c.messages
            total.fields += d.fields
            total.differing += d.differing
            total.failing += d.failing
            status = "ok" if d.failing == 0 else "FAIL"
            print(f"{status} {name}: {d.fields} fields compared, {d.differing} differ, "
                  f"{d.failing} beyond {REL_TOL:g} relative or structural")
            if d.failing:
                failed.append(name)
                for m in d.messages[:MAX_REPORTED]:
                    print(f"  {m}")
                if len(d.messages) > MAX_REPORTED:
                    print(f"  ... and {len(d.messages) - MAX_REPORTED} more")
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
    if update:
        print(f"updated the goldens of {len(CONFIGS)} configurations in {expected}")
        if failed:
            print(f"FAIL: the new goldens of {', '.join(failed)} fail the independent checks")
            return 1
        return 0
    print(f"estimate_golden: {len(CONFIGS)} configurations, {total.fields} fields compared, "
          f"{total.differing} differing fields, {total.failing} beyond tolerance")
    if failed:
        print(f"FAIL: outputs differ from the goldens in {', '.join(failed)} (if the change is "
              "intended, rerun with --update and say so in the commit)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
