#!/usr/bin/python3
"""Side-by-side comparison of softdob_learn with scikit-learn's GaussianProcessRegressor.

Same data, same model, same starts budget:
  data    x ~ U(-1, 1)^6, y = sum_d sin(2 x_d + d) + 0.1 N(0, 1) (seeded numpy), N in 250,
          1000, 2000, plus 200 query points for the predictions;
  kernel  sigma_f^2 ARD-SE(l_1..l_6) + sigma_n^2 (scikit: ConstantKernel * RBF + WhiteKernel),
          same initial values (softdob's data-driven start) and the same bounds
          (softdob's soft box: log sigma_f^2 in log var(y) +- 14, log l_d in log sd(x_d) +- 7,
          log sigma_n^2 in [log var(y) - 25, log var(y) + 3]);
  mean    constant, the same for both: scikit has no mean function, so both are given
          y - mean(y) (softdob with --mean=zero) and the sample mean is added back to the
          predictions: the two fit the identical model, so LML and predictions compare
          directly. The last column is softdob's own constant mean (--mean=constant, the
          GLS estimate as MATLAB fitrgp does) on the raw y, for reference;
  starts  R = 3: softdob --restarts=3, scikit n_restarts_optimizer=2 (its start plus 2).
Timed: the fit alone (softdob's fit_seconds from summary.json, scikit's gpr.fit), on
--threads=1 for softdob (one core, as ATLAS-BLAS scikit here) and also --threads=2.
Run:  /usr/bin/python3 benchmarks/learning/compare_sklearn.py [--bin build/learning/softdob_learn]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, WhiteKernel

D = 6
RESTARTS = 3


def make_data(n, seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1.0, 1.0, (n, D))
    y = np.sin(2.0 * x + np.arange(D)).sum(axis=1) + 0.1 * rng.normal(size=n)
    return x, y


def write_csv(path, x, y=None):
    cols = [f"x{d}" for d in range(D)] + (["y"] if y is not None else [])
    data = x if y is None else np.column_stack([x, y])
    np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="", fmt="%.17g")


def run_ours(binary, workdir, x, y, xq, threads, mean):
    data = os.path.join(workdir, "xy.csv")
    query = os.path.join(workdir, "query.csv")
    out = os.path.join(workdir, f"out_t{threads}_{mean}")
    write_csv(data, x, y)
    write_csv(query, xq)
    cmd = [binary, f"--data={data}", "--inputs=" + ",".join(f"x{d}" for d in range(D)),
           "--outputs=y", f"--out={out}", "--kernel=se", f"--mean={mean}",
           f"--restarts={RESTARTS}", "--seed=1", f"--threads={threads}", f"--predict={query}"]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f"softdob_learn failed ({proc.returncode}):\n{proc.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    pred = np.genfromtxt(os.path.join(out, "predictions.csv"), delimiter=",", names=True)
    fit = summary["fits"][0]
    return summary["fit_seconds"], wall, fit["log_marginal_likelihood"], pred["y_mean"], fit


def run_sklearn(x, y, xq):
    # softdob's DefaultTheta / DefaultThetaBox (variance of y, sd of each input).
    v = y.var()
    s = x.std(axis=0)
    kernel = (ConstantKernel(v, (v * np.exp(-14), v * np.exp(14))) *
              RBF(length_scale=s, length_scale_bounds=list(zip(s * np.exp(-7), s * np.exp(7)))) +
              WhiteKernel(0.01 * v, (v * np.exp(-25), v * np.exp(3))))
    gpr = GaussianProcessRegressor(kernel=kernel, n_restarts_optimizer=RESTARTS - 1,
                                   normalize_y=False, random_state=0)
    t0 = time.perf_counter()
    gpr.fit(x, y - y.mean())
    seconds = time.perf_counter() - t0
    return seconds, gpr.log_marginal_likelihood_value_, gpr.predict(xq) + y.mean(), gpr.kernel_


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    default_bin = os.path.join(here, "..", "..", "build", "learning", "softdob_learn")
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=default_bin, help="softdob_learn binary")
    parser.add_argument("--sizes", default="250,1000,2000")
    parser.add_argument("--sklearn-cache", default="",
                        help="folder: reuse scikit-learn results saved there for the same N "
                             "(the data are seeded), or save them there")
    args = parser.parse_args()
    import sklearn
    print(f"scikit-learn {sklearn.__version__}, numpy {np.__version__}; d = {D}, "
          f"ARD SE + noise, constant mean, {RESTARTS} starts each")
    header = (f"{'N':>5} | {'ours 1T [s]':>11} | {'ours 2T [s]':>11} | {'sklearn [s]':>11} | "
              f"{'ratio 1T':>8} | {'ratio 2T':>8} | {'LML ours':>11} | {'LML sklearn':>11} | "
              f"{'rel. diff':>9} | {'max |dmean|':>11} | {'LML GLS c.':>11}")
    rows = []
    with tempfile.TemporaryDirectory(prefix="softdob_cmp_") as work:
        for n in [int(v) for v in args.sizes.split(",")]:
            x, y = make_data(n, seed=n)
            xq, _ = make_data(200, seed=n + 1)
            ybar = y.mean()
            t1, wall1, lml1, m1, fit1 = run_ours(args.bin, work, x, y - ybar, xq, 1, "zero")
            t2, wall2, lml2, m2, _ = run_ours(args.bin, work, x, y - ybar, xq, 2, "zero")
            assert lml1 == lml2 and np.array_equal(m1, m2), "thread count changed the result"
            _, _, lml_gls, _, _ = run_ours(args.bin, work, x, y, xq, 2, "constant")
            cache = os.path.join(args.sklearn_cache, f"sklearn_{n}.json") if args.sklearn_cache else ""
            if cache and os.path.exists(cache):
                with open(cache) as f:
                    c = json.load(f)
                ts, lmls, ms, kern = c["seconds"], c["lml"], np.array(c["mean"]), c["kernel"] + " (cached)"
            else:
                ts, lmls, ms, kern = run_sklearn(x, y, xq)
                if cache:
                    os.makedirs(args.sklearn_cache, exist_ok=True)
                    with open(cache, "w") as f:
                        json.dump({"seconds": ts, "lml": lmls, "mean": ms.tolist(), "kernel": str(kern)}, f)
            rel = (lml1 - lmls) / abs(lmls)
            rows.append(f"{n:>5} | {t1:>11.3f} | {t2:>11.3f} | {ts:>11.3f} | {ts / t1:>8.1f} | "
                        f"{ts / t2:>8.1f} | {lml1:>11.4f} | {lmls:>11.4f} | {rel:>+9.1e} | "
                        f"{np.abs(m1 + ybar - ms).max():>11.2e} | {lml_gls:>11.4f}")
            print(f"N = {n}: ours theta = {np.round(fit1['theta'], 4).tolist()} "
                  f"(process wall {wall1:.2f} s / {wall2:.2f} s); sklearn kernel = {kern}", flush=True)
    print()
    print(header)
    print("-" * len(header))
    for r in rows:
        print(r)
    print("ratio = sklearn time / our time (fit only); rel. diff = (LML ours - LML sklearn) / |LML sklearn|")


if __name__ == "__main__":
    main()
