#!/usr/bin/env python3
"""The Python binding's overhead, side by side with the C++ it calls (issue 23).

  PYTHONPATH=build/python /usr/bin/python3 benchmarks/python/binding_benchmark.py [--repeats=7]

On the paper's arm (n = 3 segments, nq = 9, nu = 12; the goldens' identified model, GP and
logs in tests/data/estimate_golden) and a 60 s log at 100 Hz (the goldens' 14 s pole log
four times over, shifted in time, and cut to 6000 samples), for two estimators (the
constant observer alone, where the binding's share is largest, and the demo's learned
observer with covariance, detection and localisation), it times in one process:
  - C++ loop: Estimator::Update per sample plus the estimate.csv row (EstimateCsvLayout::
    Fill), timed in C++ (Estimator._time_update_loop): the loop softdob_estimate runs;
  - Python update: one est.update(t, q, u) per sample from a Python for loop over the
    NumPy rows, each returning an UpdateResult (copies of tau_hat, forces, covariance);
  - Python run: est.run(t, Q, U) over the whole log (GIL released, one table out).
And for the GP of Psi_hat (gp.yaml; input u, 12-D, 9 outputs): C++ Predict per input
(GP._time_predict_loop), Python gp.predict(x) per input, and gp.predict(X) on all inputs.
Each is the median over --repeats passes (each pass from a Reset); ratios are Python over
C++. Prints a Markdown table (docs/python.md has the one measured for the README).
"""
import argparse
import os
import pathlib
import platform
import statistics
import time
import warnings

import numpy as np

import softdob

ROOT = pathlib.Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "data" / "estimate_golden"


def long_log(model, samples=6000):
    """The pole log repeated, shifted in time (dt kept), cut to `samples` rows."""
    log = softdob.read_log(model, str(GOLDEN / "pole.csv"))
    t, Q, U = log["t"], log["q"], log["u"]
    dt = t[1] - t[0]
    reps = -(-samples // len(t))
    T = np.concatenate([t + k * (t[-1] + dt) for k in range(reps)])[:samples]
    return T, np.tile(Q, (reps, 1))[:samples], np.tile(U, (reps, 1))[:samples]


def median_time(fn, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def python_update_loop(est, t, Q, U):
    est.reset()
    update = est.update
    for k in range(len(t)):
        update(t[k], Q[k], U[k])


def estimator_rows(name, settings, model, t, Q, U, repeats):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        est = softdob.Estimator(model, **settings)
    n = len(t)
    cpp = est._time_update_loop(t, Q, U, repeats)
    py_update = median_time(lambda: python_update_loop(est, t, Q, U), repeats) / n

    def run():
        est.reset()
        est.run(t, Q, U, finish=False)
    py_run = median_time(run, repeats) / n
    return [(f"{name}: update per sample", cpp, py_update),
            (f"{name}: run over 60 s (per sample)", cpp, py_run)]


def gp_rows(repeats):
    gp = softdob.GP.load(str(GOLDEN / "gp.yaml"))
    X = np.random.default_rng(1).uniform(0, 5e-1, (2000, gp.input_dim))  # u scaled (1e-5 / Pa)
    cpp = gp._time_predict_loop(X, repeats)

    def single():
        predict = gp.predict
        for x in X:
            predict(x)
    py_single = median_time(single, repeats) / len(X)
    py_batch = median_time(lambda: gp.predict(X), repeats) / len(X)
    label = f"GP predict (N = {gp.num_samples}, p = {gp.input_dim}, r = {gp.output_dim})"
    return [(f"{label}: one input", cpp, py_single), (f"{label}: 2000 inputs at once", cpp, py_batch)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    model = softdob.Model.load(str(GOLDEN / "model.yaml"))
    t, Q, U = long_log(model)
    D = str(GOLDEN)
    rows = estimator_rows("constant observer, no covariance", dict(observer="constant", gamma0=0.5, point="3:1"),
                          model, t, Q, U, args.repeats)
    rows += estimator_rows("learned observer + covariance + detection",
                           dict(observer="learned", gamma0=0.5, gp=D + "/gp.yaml", gp_input="u", point="3:1",
                                calibration_log=D + "/cal.csv", calibration_motion=False),
                           model, t, Q, U, args.repeats)
    rows += gp_rows(args.repeats)
    load = os.getloadavg()[0]
    print(f"binding_benchmark: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load {load:.2f}, median of {args.repeats}, nq = {model.nq}, {len(t)} samples\n")
    print("| call | C++ [us] | Python [us] | Python / C++ |")
    print("|---|---|---|---|")
    for label, cpp, py in rows:
        print(f"| {label} | {cpp * 1e6:.2f} | {py * 1e6:.2f} | {py / cpp:.2f} |")


if __name__ == "__main__":
    main()
