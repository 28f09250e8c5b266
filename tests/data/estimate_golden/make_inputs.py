#!/usr/bin/env python3
"""Cuts the golden test's input logs from the demo's twin logs (scripts/demo.sh, run with
the binaries of commit d37f858). Run once; the outputs are committed. Every number's text
is copied unchanged from the source line (no reformatting), only rows and columns are
dropped:

  pole.csv   out/demo/twin/pole_set0_log.csv, t < POLE_END s (pushes 1 and 2 with their
             releases), columns t, q*, u*, f_ext*, p_ext* (q_clean* dropped)
  table.csv  out/demo/twin/table_50kPa_log.csv, t < TABLE_END s, same columns
  cal.csv    out/demo/twin/calibration_log.csv (contact-free random-pressure holds),
             every CAL_STEP-th row (100 Hz -> 10 Hz), t < CAL_END s, columns t, q*, u*
  sim2.csv   log.csv of `softdob_simulate --scenario=sim2 --duration=20 --sample_rate=10`
             (the paper's 6-DOF simulation model, sim2_model.yaml = its model.yaml): the
             only log with tau_ext ground truth; columns t, q*, u*, tau_ext*, f_ext*, p_ext*
             (q_true*, qd_true* dropped)
  rejected.csv  the first 100 rows of table.csv with q0 of data rows 0 and 50 replaced by
             1e200: the observer rejects them (row 0: Reset fails, row 1 resets again; row
             50: Update fails), the only input that exercises the rejected-sample path

  python3 make_inputs.py DEMO_TWIN_DIR SIMULATE_OUT_DIR OUT_DIR
"""
import sys

POLE_END = 14.0
TABLE_END = 6.0
CAL_STEP = 10
CAL_END = 48.25  # two 24 s holds (the third starts at 48.5 s)


def keep_column(name, with_truth):
    if name == "t":
        return True
    if name.startswith("q_clean"):
        return False
    if name[0] in "qu" and name[1:].isdigit():
        return True
    return with_truth and any(name.startswith(p) for p in ("tau_ext", "f_ext", "p_ext"))


def cut(src, dst, t_end, step=1, with_truth=True):
    with open(src) as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    keep = [i for i, c in enumerate(header) if keep_column(c, with_truth)]
    out = [",".join(header[i] for i in keep)]
    for n, line in enumerate(lines[1:]):
        fields = line.split(",")
        if float(fields[0]) >= t_end:
            break
        if n % step == 0:
            out.append(",".join(fields[i] for i in keep))
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"{dst}: {len(out) - 1} rows, {len(keep)} columns")


if __name__ == "__main__":
    src, sim, dst = sys.argv[1], sys.argv[2], sys.argv[3]
    cut(f"{src}/pole_set0_log.csv", f"{dst}/pole.csv", POLE_END)
    cut(f"{src}/table_50kPa_log.csv", f"{dst}/table.csv", TABLE_END)
    cut(f"{src}/calibration_log.csv", f"{dst}/cal.csv", CAL_END, CAL_STEP, with_truth=False)
    cut(f"{sim}/log.csv", f"{dst}/sim2.csv", 1e9)
    with open(f"{dst}/table.csv") as f:
        lines = f.read().splitlines()[:101]
    q0 = lines[0].split(",").index("q0")
    for n in (1, 51):
        fields = lines[n].split(",")
        fields[q0] = "1e200"
        lines[n] = ",".join(fields)
    with open(f"{dst}/rejected.csv", "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"{dst}/rejected.csv: 100 rows")
