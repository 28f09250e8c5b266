"""identify from Python: known stiffness recovered from exact statics; the CLI's result."""
import re

import numpy as np
import pytest

import softdob
from conftest import run_cli


def equilibrium(model, u, q0):
    """q with K q + G(q) = A(q) u (eq. 1 at rest), by Newton with a central-difference Jacobian."""
    def residual(q):
        d = model.dynamics(q, np.zeros(model.nq))
        return d["elastic"] + d["G"] - d["A"] @ u
    q = q0.copy()
    for _ in range(30):
        r = residual(q)
        J = np.column_stack([(residual(q + e) - residual(q - e)) / 2e-7 for e in np.eye(model.nq) * 1e-7])
        q -= np.linalg.solve(J, r)
        if np.abs(r).max() < 1e-12:
            break
    return q


def statics_log(model, holds=12, seed=11):
    """Exact rest phases: random chamber pressures held 2 s each at 100 Hz."""
    rng = np.random.default_rng(seed)
    t, Q, U = [], [], []
    q = np.zeros(model.nq)
    for h in range(holds):
        u = rng.uniform(0, 4e4, model.nu)  # up to 40 kPa, as the paper's arm
        q = equilibrium(model, u, q)
        for k in range(200):
            t.append(2.0 * h + 0.01 * k)
            Q.append(q)
            U.append(u)
    return np.array(t), np.array(Q), np.array(U)


def scaled_stiffness_file(golden, tmp_path, factor):
    text = (golden / "model.yaml").read_text()
    line = re.search(r"stiffness:\n  diagonal: \[(.*)\]", text)
    values = [float(v) * factor for v in line.group(1).split(",")]
    path = tmp_path / "initial.yaml"
    path.write_text(text.replace(line.group(1), ", ".join(repr(v) for v in values)))
    return path


def test_identify_recovers_the_stiffness_of_exact_statics(golden, tmp_path):
    truth = softdob.Model.load(str(golden / "model.yaml"))
    log = statics_log(truth)
    initial = scaled_stiffness_file(golden, tmp_path, 1.3)
    r = softdob.identify(str(initial), [log], transients=False, consistency_check=False)
    K = np.diag(r["model"].stiffness)
    np.testing.assert_allclose(K, np.diag(truth.stiffness), rtol=1e-6)  # noise-free: solver tolerance
    assert all(p["identifiable"] for p in r["parameters"])
    assert not np.allclose(np.diag(softdob.Model.load(str(initial)).stiffness), K, rtol=0.1)


def test_arrays_and_files_give_the_clis_model(golden, tmp_path):
    truth = softdob.Model.load(str(golden / "model.yaml"))
    t, Q, U = statics_log(truth, holds=12, seed=12)
    Q = Q + np.random.default_rng(1).normal(0, 2e-5, Q.shape)  # mocap-like noise
    path = str(tmp_path / "log.csv")
    softdob.write_csv(path, ["t"] + [f"q{a}" for a in range(truth.nq)] + [f"u{a}" for a in range(truth.nu)],
                      np.column_stack([t, Q, U]))
    initial = str(scaled_stiffness_file(golden, tmp_path, 0.8))
    settings = dict(stiffness="per_segment", rest_threshold=2e-3, transients=False, consistency_check=False)
    with pytest.warns(RuntimeWarning, match="not excited"):  # the CLI's warnings, as Python warnings
        from_file = softdob.identify(initial, [path], **settings)
    with pytest.warns(RuntimeWarning, match="not excited"):
        from_arrays = softdob.identify(initial, [(t, np.loadtxt(path, delimiter=",", skiprows=1)[:, 1:1 + truth.nq], U)],
                                       **settings)
    run_cli("softdob_identify", f"--model={initial}", f"--logs={path}", f"--out={tmp_path / 'cli'}",
            "--stiffness=per_segment", "--rest_threshold=2e-3", "--transients=false", "--consistency_check=false")
    from_file["model"].save(str(tmp_path / "py.yaml"))
    assert (tmp_path / "py.yaml").read_text() == (tmp_path / "cli" / "model.yaml").read_text()
    np.testing.assert_array_equal(from_arrays["model"].stiffness, from_file["model"].stiffness)
    names = [p["name"] for p in from_file["parameters"]]
    assert names == [f"stiffness.segment{i}.{k}" for i in (1, 2, 3) for k in ("bending", "elongation")]


def test_bad_settings_and_logs_are_value_errors(golden):
    model = softdob.Model.load(str(golden / "model.yaml"))
    t = np.arange(20) * 0.01
    with pytest.raises(ValueError, match="unknown setting 'rest'"):
        softdob.identify(model, [(t, np.zeros((20, model.nq)), np.zeros((20, model.nu)))], rest=1e-3)
    with pytest.raises(ValueError, match="identification.stiffness.*per_everything"):
        softdob.identify(model, [(t, np.zeros((20, model.nq)), np.zeros((20, model.nu)))], stiffness="per_everything")
    with pytest.raises(ValueError, match=r"logs\[0\] t: not strictly increasing"):
        softdob.identify(model, [(t[::-1], np.zeros((20, model.nq)), np.zeros((20, model.nu)))])
    with pytest.raises(ValueError, match=r"logs\[0\] Q: expected shape"):
        softdob.identify(model, [(t, np.zeros((20, 3)), np.zeros((20, model.nu)))])
