#!/usr/bin/python3
"""A straightforward NumPy implementation of softdob's PCC dynamics, used as a peer.

This is what a researcher would write from docs/model.md (Kinematics, Dynamics) without softdob's
composite-inertia tricks: per quadrature point, forward kinematics by chaining 4x4
homogeneous transforms, the translational Jacobian Jv column by column from the analytic
derivative of each segment transform, and then

    B   = sum_i m_i sum_k w_k Jv^T Jv
    G   = -sum_i m_i sum_k w_k Jv^T g                       (gradient of V = -sum m g.p)
    Cqd = sum_i m_i sum_k w_k Jv^T (dJv/dt qd)              (dJv/dt by a central
                                                             difference along qd)
    A_i = J_i^T, J_i(:, k) = first two entries of axial(dR_i/dq_k R_i^T) at s = 1

with the Gauss-Legendre rule from numpy.polynomial.legendre.leggauss mapped to [0, 1].
Only the no-elongation, paired-torque case (the paper's simulation robot) is covered.

Segment transform (alpha(u) = sin(sqrt u)/sqrt u, beta(u) = (1 - cos sqrt u)/u,
a = s dx/d, b = s dy/d, u = a^2 + b^2, K = [[0, 0, -a], [0, 0, -b], [a, b, 0]]):

    R = I + alpha K + beta K^2        (= the paper's printed R, since K^2 = the beta block)
    t = s L [-beta a, -beta b, alpha]

Usage:
    numpy_pcc.py check  --inspect=BUILD/problems/softdob_inspect   (exit 1 on mismatch)
    numpy_pcc.py time   --sizes=3,6,12,24 [--repeat=7] [--min-time=0.2]   (JSON to stdout)
    numpy_pcc.py points --inspect=... --sizes=3,6,12,24   (same point count as softdob?)
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

# ---------------------------------------------------------------------------------------
# Model


class Model:
    """n identical-or-not PCC segments, paired torques, SI units."""

    def __init__(self, lengths, radii, masses, gravity=(0.0, 0.0, 9.81), points=None):
        self.L = np.asarray(lengths, float)
        self.d = np.asarray(radii, float)
        self.m = np.asarray(masses, float)
        self.g = np.asarray(gravity, float)
        self.n = len(self.L)
        self.nq = 2 * self.n
        if points is None:
            points = choose_quadrature(self)
        self.set_points(points)

    def set_points(self, points):
        x, w = np.polynomial.legendre.leggauss(points)
        self.points = points
        self.nodes = 0.5 * (x + 1.0)  # [-1, 1] -> [0, 1]
        self.weights = 0.5 * w


def paper_model(n, points=None):
    """n copies of the paper's simulated segment (L0 = d = 0.1 m, m = 0.1 kg), as in
    benchmarks/problems/model_fixture.h and problems/scenarios.cc."""
    return Model([0.1] * n, [0.1] * n, [0.1] * n, points=points)


def fixture_state(n):
    """q, qd of benchmarks/problems/model_fixture.h."""
    i = np.arange(2 * n)
    return 0.05 * np.sin(1.3 * i + 0.2), 0.1 * np.cos(0.7 * i)


# ---------------------------------------------------------------------------------------
# One segment


def bending_functions(u):
    """alpha, beta and their u-derivatives; Taylor series near u = 0 (exact at q = 0)."""
    if u < 0.1:
        # alpha = sum (-u)^k/(2k+1)!, beta = sum (-u)^k/(2k+2)!; 8 terms: error < 1e-21.
        ka = np.array([(-1) ** k / math.factorial(2 * k + 1) for k in range(8)])
        kb = np.array([(-1) ** k / math.factorial(2 * k + 2) for k in range(8)])
        powers = u ** np.arange(8)
        dpowers = np.arange(8) * np.concatenate(([0.0], powers[:-1]))
        return ka @ powers, kb @ powers, ka @ dpowers, kb @ dpowers
    th = math.sqrt(u)
    s, c = math.sin(th), math.cos(th)
    alpha = s / th
    beta = (1.0 - c) / u
    return alpha, beta, (c - alpha) / (2.0 * u), (0.5 * alpha - beta) / u


def segment_transform(dx, dy, L, d, s):
    """T (4x4) of the frame at fraction s of a segment in its base frame, and
    [dT/d dx, dT/d dy] (each 4x4), by differentiating R = I + alpha K + beta K^2 and t."""
    a, b = s * dx / d, s * dy / d
    u = a * a + b * b
    alpha, beta, dalpha, dbeta = bending_functions(u)
    K = np.array([[0.0, 0.0, -a], [0.0, 0.0, -b], [a, b, 0.0]])
    K2 = K @ K
    T = np.eye(4)
    T[:3, :3] += alpha * K + beta * K2
    T[:3, 3] = s * L * np.array([-beta * a, -beta * b, alpha])
    dT = []
    for k, vk in enumerate((a, b)):
        du = 2.0 * vk  # du/da or du/db
        dK = np.zeros((3, 3))
        dK[k, 2], dK[2, k] = -1.0, 1.0
        dR = dalpha * du * K + alpha * dK + dbeta * du * K2 + beta * (dK @ K + K @ dK)
        dt = -(dbeta * du) * np.array([a, b, 0.0])
        dt[k] -= beta
        dt[2] = dalpha * du
        D = np.zeros((4, 4))
        D[:3, :3] = dR * (s / d)  # chain rule: da/d dx = s/d
        D[:3, 3] = s * L * dt * (s / d)
        dT.append(D)
    return T, dT


# ---------------------------------------------------------------------------------------
# Whole robot


def point_jacobians(model, q):
    """Yields (i, w_k, p, Jv) for every quadrature point of every segment: p (3) in S_0,
    Jv (3 x nq). Chains the 4x4 transforms: P_j = T_0 ... T_{j-1}; the column of a
    coordinate of segment j < i is P_j dT_j r_{j+1}, r_{j+1} the point in frame S_{j+1}."""
    n, nq = model.n, model.nq
    full = [segment_transform(q[2 * j], q[2 * j + 1], model.L[j], model.d[j], 1.0)
            for j in range(n)]
    prefix = [np.eye(4)]
    for j in range(n):
        prefix.append(prefix[-1] @ full[j][0])
    for i in range(n):
        for s, w in zip(model.nodes, model.weights):
            Ts, dTs = segment_transform(q[2 * i], q[2 * i + 1], model.L[i], model.d[i], s)
            Jv = np.zeros((3, nq))
            r = Ts[:, 3]  # the point in S_i (homogeneous)
            for k in range(2):
                Jv[:, 2 * i + k] = (prefix[i] @ dTs[k][:, 3])[:3]
            p = (prefix[i] @ r)[:3]
            for j in range(i - 1, -1, -1):
                for k in range(2):
                    Jv[:, 2 * j + k] = (prefix[j] @ full[j][1][k] @ r)[:3]
                r = full[j][0] @ r  # now in S_j
            yield i, w, p, Jv


def fd_step(model, qd):
    """Central-difference step h [s] along qd: the fastest bending angle (qd / d) moves by
    6e-6 rad ~ eps^(1/3), the step that balances truncation (h^2) against rounding
    (eps / h)."""
    rate = np.max(np.abs(qd) / np.repeat(model.d, 2))
    return 6e-6 / rate if rate > 0 else 1.0


def mass_gravity_coriolis(model, q, qd):
    """B (nq x nq), G (nq), Cqd (nq) at (q, qd)."""
    nq = model.nq
    B = np.zeros((nq, nq))
    G = np.zeros(nq)
    Cqd = np.zeros(nq)
    if not np.any(qd):  # at rest C qd = 0: skip the difference quotient
        for i, w, p, Jv in point_jacobians(model, q):
            mw = model.m[i] * w
            B += mw * (Jv.T @ Jv)
            G -= mw * (Jv.T @ model.g)
        return B, G, Cqd
    h = fd_step(model, qd)
    plus = point_jacobians(model, q + h * qd)
    minus = point_jacobians(model, q - h * qd)
    for (i, w, p, Jv), (_, _, _, Jp), (_, _, _, Jm) in zip(point_jacobians(model, q), plus,
                                                             minus):
        mw = model.m[i] * w
        B += mw * (Jv.T @ Jv)
        G -= mw * (Jv.T @ model.g)
        bias = ((Jp - Jm) / (2.0 * h)) @ qd  # dJv/dt qd along the motion (qdd = 0)
        Cqd += mw * (Jv.T @ bias)
    return B, G, Cqd


def axial(W):
    return 0.5 * np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]])


def actuation(model, q):
    """A (nq x 2n), paired torques: A_i = J_i^T, J_i(:, k) = axial(dR_i/dq_k R_i^T)[:2]."""
    A = np.zeros((model.nq, 2 * model.n))
    for i in range(model.n):
        T, dT = segment_transform(q[2 * i], q[2 * i + 1], model.L[i], model.d[i], 1.0)
        J = np.column_stack([axial(dT[k][:3, :3] @ T[:3, :3].T)[:2] for k in range(2)])
        A[2 * i:2 * i + 2, 2 * i:2 * i + 2] = J.T
    return A


def choose_quadrature(model, max_angle=3.2, rel_tol=1e-12, max_points=40):
    """The convergence test of softdob's ChooseQuadrature (problems/dynamics.cc), repeated
    here so that a model file without quadrature_points gets the same rule: the smallest
    count whose B and G at two strongly bent probes change by < rel_tol (max-norm) with one
    more point."""
    n = model.n
    probes = []
    for frac in (0.3, 1.0):
        q = np.zeros(2 * n)
        for i in range(n):
            phi = 0.7 * i + 0.3
            q[2 * i] = frac * max_angle * model.d[i] * math.cos(phi)
            q[2 * i + 1] = frac * max_angle * model.d[i] * math.sin(phi)
        probes.append(q)
    zero = np.zeros(2 * n)

    def eval_bg(points, q):
        model.set_points(points)
        B, G, _ = mass_gravity_coriolis(model, q, zero)
        return B, G

    for points in range(2, max_points):
        ok = True
        for q in probes:
            b0, g0 = eval_bg(points, q)
            b1, g1 = eval_bg(points + 1, q)
            eb = np.max(np.abs(b1 - b0)) / np.max(np.abs(b1))
            gs = max(np.max(np.abs(g1)), 1e-300)
            eg = np.max(np.abs(g1 - g0)) / gs
            if eb > rel_tol or (np.max(np.abs(g1)) > 0 and eg > rel_tol):
                ok = False
        if ok:
            return points
    return max_points


# ---------------------------------------------------------------------------------------
# Correctness check against softdob_inspect

# Tolerances (relative to the max-norm of softdob's value).
#  - B, G, A: both sides evaluate the same closed forms and the same quadrature rule in
#    double precision; only rounding differs (~1e-15 relative), so 1e-9 is strict and
#    still far from rounding noise.
#  - Cqd: the NumPy side takes dJv/dt by a central difference (step ~ eps^(1/3) in the
#    bending angle): truncation ~ h^2 and rounding ~ eps/h, both ~1e-11 relative times the
#    size of the third derivatives; 1e-6 is the finite-difference tolerance and still
#    catches any formula error (those show up at 1e-2 or worse).
TOL = {"B": 1e-9, "G": 1e-9, "A": 1e-9, "Cqd": 1e-6}


def write_model_yaml(path, n, points=None):
    with open(path, "w") as f:
        f.write("name: numpy_check_%d\nsegments:\n" % n)
        for _ in range(n):
            f.write("  - {rest_length: 0.1, radius: 0.1, mass: 0.1}\n")
        f.write("stiffness: {scalar: 3}\ndamping: {scalar: 3}\ngravity: [0, 0, 9.81]\n")
        f.write("actuation:\n  model: paired_torques\n")
        if points is not None:
            f.write("quadrature_points: %d\n" % points)


def check_case(inspect, model_path, model, label):
    q, qd = fixture_state(model.n)
    fmt = lambda v: ",".join(repr(float(x)) for x in v)
    out = subprocess.run([inspect, "--model=" + model_path, "--q=" + fmt(q), "--qd=" + fmt(qd)],
                         check=True, capture_output=True, text=True).stdout
    ref = json.loads(out)
    B, G, Cqd = mass_gravity_coriolis(model, q, qd)
    mine = {"B": B, "G": G, "Cqd": Cqd, "A": actuation(model, q)}
    ok = True
    print("%s (n = %d, %d quadrature points, fixture q and qd):" % (label, model.n, model.points))
    for key in ("B", "G", "Cqd", "A"):
        r = np.array(ref[key], float)
        diff = np.max(np.abs(mine[key] - r))
        rel = diff / np.max(np.abs(r))
        good = rel <= TOL[key]
        ok &= bool(good)
        print("  %-3s max|numpy - softdob| = %.3e  (max|softdob| = %.3e, relative %.3e, "
              "tol %.0e) %s" % (key, diff, np.max(np.abs(r)), rel, TOL[key],
                                "ok" if good else "MISMATCH"))
    return ok


def check_segment_derivatives():
    """The analytic dT against a complex-step derivative (exact to rounding) of the same
    closed form, at a strongly and a slightly bent segment and at s = 0.37."""
    def T_complex(dx, dy, L, d, s):
        a, b = s * dx / d, s * dy / d
        u = a * a + b * b
        th = np.sqrt(u)
        alpha, beta = np.sin(th) / th, (1 - np.cos(th)) / u
        K = np.array([[0, 0, -a], [0, 0, -b], [a, b, 0]], dtype=complex)
        T = np.eye(4, dtype=complex)
        T[:3, :3] += alpha * K + beta * K @ K
        T[:3, 3] = s * L * np.array([-beta * a, -beta * b, alpha])
        return T

    worst = 0.0
    for dx, dy in ((0.21, -0.13), (0.004, 0.003)):
        _, dT = segment_transform(dx, dy, 0.1, 0.1, 0.37)
        for k in range(2):
            h = 1e-30
            args = [dx + 0j, dy + 0j]
            args[k] += 1j * h
            cs = T_complex(args[0], args[1], 0.1, 0.1, 0.37).imag / h
            worst = max(worst, np.max(np.abs(cs - dT[k])))
    print("segment dT, analytic vs complex step: max abs difference %.3e" % worst)
    return worst < 1e-12


def cpp_points(inspect, n, guess):
    """The number of points softdob's ChooseQuadrature picks for the n-segment paper model:
    softdob_inspect's B and G for a file without quadrature_points are compared with files
    that set it to guess - 1, guess, guess + 1, at a strongly bent configuration (where
    neighbouring rules differ); the count whose output is identical is the one used."""
    q = np.zeros(2 * n)
    for i in range(n):
        phi = 0.7 * i + 0.3
        q[2 * i], q[2 * i + 1] = 0.32 * math.cos(phi), 0.32 * math.sin(phi)
    fmt = ",".join(repr(float(x)) for x in q)

    def run(path):
        out = json.loads(subprocess.run([inspect, "--model=" + path, "--q=" + fmt], check=True,
                                        capture_output=True, text=True).stdout)
        return out["B"], out["G"]

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "auto.yaml")
        write_model_yaml(path, n)
        chosen = run(path)
        for p in (guess - 1, guess, guess + 1):
            write_model_yaml(path, n, points=p)
            if run(path) == chosen:
                return p
    return None


def run_points(inspect, sizes):
    ok = True
    for n in sizes:
        p = paper_model(n).points
        c = cpp_points(inspect, n, p) if inspect else None
        print("n = %d: numpy choose_quadrature %d points, softdob ChooseQuadrature %s" %
              (n, p, c if c is not None else "not in %d..%d" % (p - 1, p + 1)))
        ok &= c == p
    return 0 if ok else 1


def run_check(inspect, shipped_model):
    ok = check_segment_derivatives()
    # n = 3: the shipped model file (no quadrature_points: both sides use the convergence
    # test); n = 6: a temporary file with the count written out.
    ok &= check_case(inspect, shipped_model, paper_model(3), "shipped " + shipped_model)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "pcc6.yaml")
        m6 = paper_model(6)
        write_model_yaml(path, 6, points=m6.points)
        ok &= check_case(inspect, path, m6, "temporary model file")
    print("CHECK", "PASSED" if ok else "FAILED")
    return 0 if ok else 1


# ---------------------------------------------------------------------------------------
# Timing


def run_time(sizes, repeat, min_time):
    """Median per-call time of one B + Cqd + G evaluation, with timeit, twice: wall clock
    (time.perf_counter, timeit's default) and process CPU time (time.process_time), since
    the machine may be shared."""
    results = []
    for n in sizes:
        model = paper_model(n)
        q, qd = fixture_state(n)
        f = lambda: mass_gravity_coriolis(model, q, qd)
        number, _ = timeit.Timer(f).autorange()  # calls per sample so that a sample >= 0.2 s
        number = max(1, int(math.ceil(number * min_time / 0.2)))
        row = {"n": n, "points": model.points, "number": number}
        for key, clock in (("wall", time.perf_counter), ("cpu", time.process_time)):
            samples = [t / number for t in
                       timeit.Timer(f, timer=clock).repeat(repeat=repeat, number=number)]
            row[key + "_median_s"] = float(np.median(samples))
            row[key + "_samples_s"] = samples
        results.append(row)
        print("numpy n = %d: %d points, median %.1f us wall, %.1f us CPU over %d x %d calls" %
              (n, model.points, 1e6 * row["wall_median_s"], 1e6 * row["cpu_median_s"], repeat,
               number), file=sys.stderr)
    json.dump({"numpy": np.__version__, "python": sys.version.split()[0],
               "results": results}, sys.stdout, indent=1)
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=["check", "time", "points"])
    ap.add_argument("--inspect", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "build", "problems",
        "softdob_inspect"))
    ap.add_argument("--model", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "models",
        "paper_simulation.yaml"))
    ap.add_argument("--sizes", default="3,6,12,24")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--min-time", type=float, default=0.2, help="seconds per sample")
    args = ap.parse_args()
    sizes = [int(x) for x in args.sizes.split(",")]
    if args.mode == "check":
        return run_check(args.inspect, os.path.normpath(args.model))
    if args.mode == "points":
        return run_points(args.inspect, sizes)
    run_time(sizes, args.repeat, args.min_time)
    return 0


if __name__ == "__main__":
    sys.exit(main())
