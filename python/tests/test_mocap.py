"""read_mocap: softdob_frames' import from Python, equal to the CLI's log.csv."""
import filecmp

import numpy as np
import pytest

import softdob
from conftest import run_cli


def write_frames(model, path, n=50, seed=4):
    """A frames CSV (mocap_import.h's plain format: t, e{k}_x.., e{k}_R11..R33) of a known q(t)."""
    rng = np.random.default_rng(seed)
    t = 0.01 * np.arange(n)
    Q = 0.005 * np.sin(2 * np.pi * 0.5 * t[:, None] + rng.uniform(0, 6, model.nq))
    cols = ["t"]
    for k in range(1, model.num_segments + 1):
        cols += [f"e{k}_{a}" for a in "xyz"] + [f"e{k}_R{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    rows = []
    for tk, q in zip(t, Q):
        R, o = model.frames(q)
        rows.append([tk] + [v for k in range(1, model.num_segments + 1) for v in (*o[k], *R[k].ravel())])
    softdob.write_csv(str(path), cols, np.array(rows))
    return t, Q


def test_read_mocap_recovers_q_and_writes_the_clis_log(golden, tmp_path):
    model = softdob.Model.load(str(golden / "model.yaml"))
    t, Q = write_frames(model, tmp_path / "frames.csv")
    U = np.repeat(np.arange(6.0)[:, None] * 1e3, model.nu, axis=1)  # commands at 0, 0.1, .. 0.5 s
    softdob.write_csv(str(tmp_path / "inputs.csv"), ["t"] + [f"u{a}" for a in range(model.nu)],
                      np.column_stack([0.1 * np.arange(6), U]))
    r = softdob.read_mocap(model, str(tmp_path / "frames.csv"), format="frames", inputs=str(tmp_path / "inputs.csv"))
    np.testing.assert_allclose(r["q"], Q, atol=1e-9)  # exact frames: the inverse map's round-off
    np.testing.assert_array_equal(r["u"][:, 0], 1e3 * np.floor(t / 0.1 + 1e-9))  # the command in force
    assert r["frames_read"] == len(t) and r["dropped"] == 0
    run_cli("softdob_frames", f"--model={golden}/model.yaml", f"--input={tmp_path}/frames.csv", "--format=frames",
            f"--inputs={tmp_path}/inputs.csv", f"--out={tmp_path}/cli", "--plots=false")
    softdob.write_csv(str(tmp_path / "log.csv"), r["columns"], r["log"])
    assert filecmp.cmp(tmp_path / "log.csv", tmp_path / "cli" / "log.csv", shallow=False)


def test_bad_recordings_name_the_file_and_field(golden, tmp_path):
    model = softdob.Model.load(str(golden / "model.yaml"))
    with pytest.raises(ValueError, match="--format: expected motive or frames"):
        softdob.read_mocap(model, "x.csv", format="c3d")
    with pytest.raises(ValueError, match="--rigid_bodies"):
        softdob.read_mocap(model, "x.csv", format="motive")
    write_frames(model, tmp_path / "frames.csv", n=5)
    text = (tmp_path / "frames.csv").read_text().replace("e2_R11", "e2_Rxx")
    (tmp_path / "bad.csv").write_text(text)
    with pytest.raises(ValueError, match=rf"{tmp_path}/bad.csv:1: e2_qx: required column is missing"):
        softdob.read_mocap(model, str(tmp_path / "bad.csv"), format="frames")
