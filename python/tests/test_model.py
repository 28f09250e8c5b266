"""Model from Python: kinematics against finite differences, eq. (1)'s balance, frames -> q."""
import numpy as np
import pytest

import softdob


@pytest.fixture
def model(golden):
    return softdob.Model.load(str(golden / "model.yaml"))


def bent(model, seed=3):
    return np.random.default_rng(seed).uniform(-0.01, 0.01, model.nq)  # up to 10 mm: ~30 deg per segment


def test_body_point_jacobian_is_the_derivative_of_the_point(model):
    q = bent(model)
    for segment in range(model.num_segments):
        for s in (0.3, 1.0):
            p, Jv, _ = model.body_point(q, segment, s)
            fd = np.zeros((3, model.nq))
            h = 1e-6  # central differences: error ~ h^2 |p'''| ~ 1e-12 m/m against Jv ~ 1
            for a in range(model.nq):
                dq = np.zeros(model.nq)
                dq[a] = h
                fd[:, a] = (model.body_point(q + dq, segment, s)[0] - model.body_point(q - dq, segment, s)[0]) / (2 * h)
            np.testing.assert_allclose(Jv, fd, atol=1e-8)
            assert np.all(Jv[:, model.nq // model.num_segments * (segment + 1):] == 0)  # distal columns


def test_forward_dynamics_balances_equation_one(model):
    rng = np.random.default_rng(5)
    q, qd = bent(model), rng.normal(0, 0.01, model.nq)
    u, tau = rng.uniform(0, 3e4, model.nu), rng.normal(0, 0.1, model.nq)
    d = model.dynamics(q, qd)
    qdd = model.forward_dynamics(q, qd, u, tau)
    lhs = d["B"] @ qdd + d["Cqd"] + d["G"] + d["elastic"] + d["damping"]
    np.testing.assert_allclose(lhs, d["A"] @ u + tau, rtol=0, atol=1e-9 * np.abs(d["A"] @ u).max())
    np.testing.assert_allclose(d["B"], d["B"].T, atol=1e-15)
    assert np.all(np.linalg.eigvalsh(d["B"]) > 0)


def quaternion_of(R):
    """(w, x, y, z) of a rotation matrix (Shepperd's method, w >= 0 branch is enough here)."""
    w = np.sqrt(max(0.0, 1.0 + np.trace(R))) / 2.0
    return np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])


def test_frames_to_q_inverts_the_forward_kinematics(model):
    q = bent(model)
    R, o = model.frames(q)
    assert R.shape == (model.num_segments + 1, 3, 3) and o.shape == (model.num_segments + 1, 3)
    fit = model.fit_frames(np.array([quaternion_of(r) for r in R]), o)
    np.testing.assert_allclose(fit["q"], q, atol=1e-9)  # exact frames: the inverse map's round-off
    assert max(fit["position_error"]) < 1e-9


def test_bad_model_file_names_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nsegments: []\n")
    with pytest.raises(ValueError, match=str(bad)):
        softdob.Model.load(str(bad))
    with pytest.raises(ValueError, match="No such file|cannot|not found|open"):
        softdob.Model.load(str(tmp_path / "missing.yaml"))


def test_wrong_sizes_are_value_errors_not_aborts(model):
    with pytest.raises(ValueError, match="q: expected 9 values"):
        model.body_point(np.zeros(2), 0)
    with pytest.raises(ValueError, match="segment"):
        model.body_point(np.zeros(model.nq), 3)
    with pytest.raises(ValueError, match="unit quaternion"):
        model.fit_frames(np.zeros((4, 4)), np.zeros((4, 3)))
