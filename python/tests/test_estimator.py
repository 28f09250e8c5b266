"""The Estimator from Python: the same numbers as softdob_estimate, per sample and in batch."""
import filecmp
import json
import warnings

import numpy as np
import pytest

import softdob
from conftest import run_cli

# (settings as the CLI's flags, the same as keyword arguments): the goldens' learned_pole
# (the demo's learned observer), tuned_gp_pole (gain schedule + GP) and a constant observer
# at every segment tip with zoh and the damped pseudo-inverse.
CONFIGS = {
    "learned_pole": dict(observer="learned", gamma0=0.5, gp="{D}/gp.yaml", gp_input="u", point="3:1",
                         calibration_log="{D}/cal.csv", calibration_motion=False),
    "tuned_gp_pole": dict(gains="{D}/gains.yaml", gp="{D}/gp.yaml", gp_input="u", point="3:1",
                          calibration_log="{D}/cal.csv", calibration_motion=False),
    "constant_tips": dict(observer="constant", gamma0=2.0, point="all", hold="zoh", pinv="damped",
                          pinv_damping=1e-2, calibration_log="{D}/cal.csv", calibration_motion=False,
                          false_alarm_rate=0.001),
}


def flag(key, value):
    if isinstance(value, bool):
        value = "true" if value else "false"
    return f"--{key}={value}"


def settings_of(name, golden):
    return {k: (v.format(D=golden) if isinstance(v, str) else v) for k, v in CONFIGS[name].items()}


def make_estimator(model, settings):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the goldens' GP predates input records
        return softdob.Estimator(model, **settings)


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_batch_run_writes_the_clis_files_byte_for_byte(name, golden, tmp_path):
    settings = settings_of(name, golden)
    cli = tmp_path / "cli"
    run_cli("softdob_estimate", f"--model={golden}/model.yaml", f"--log={golden}/pole.csv",
            *[flag(k, v) for k, v in settings.items()], f"--out={cli}", "--plots=false", "--report=false")
    model = softdob.Model.load(str(golden / "model.yaml"))
    est = make_estimator(model, settings)
    log = softdob.read_log(model, str(golden / "pole.csv"))
    out = est.run(log["t"], log["q"], log["u"])
    softdob.write_csv(str(tmp_path / "estimate.csv"), out["columns"], out["table"])
    events = est.events()
    softdob.write_csv(str(tmp_path / "events.csv"), events["columns"], events["table"])
    assert filecmp.cmp(tmp_path / "estimate.csv", cli / "estimate.csv", shallow=False)
    assert filecmp.cmp(tmp_path / "events.csv", cli / "events.csv", shallow=False)
    assert est.covariance_json == (cli / "covariance.json").read_text()
    assert events["table"].shape[0] >= 1  # the pole log's pushes are detected


def test_streaming_updates_equal_the_batch_run(golden):
    settings = settings_of("learned_pole", golden)
    model = softdob.Model.load(str(golden / "model.yaml"))
    log = softdob.read_log(model, str(golden / "pole.csv"))
    batch = make_estimator(model, settings)
    out = batch.run(log["t"], log["q"], log["u"])
    cols = {c: i for i, c in enumerate(out["columns"])}
    stream = make_estimator(model, settings)
    closed = []
    for k in range(len(log["t"])):
        r = stream.update(log["t"][k], log["q"][k], log["u"][k])
        row = out["table"][k]
        assert r.status == "ok"
        np.testing.assert_array_equal(r.tau_hat, row[[cols[f"tau_hat{a}"] for a in range(model.nq)]])
        np.testing.assert_array_equal(r.forces[0], row[[cols[f"f_hat{a}"] for a in range(3)]])
        assert r.statistic == row[cols["statistic"]]
        assert r.in_contact == bool(row[cols["in_contact"]])
        assert r.tau_cov.shape == (model.nq, model.nq)
        np.testing.assert_array_equal(np.diag(r.tau_cov), row[[cols[f"tau_hat_var{a}"] for a in range(model.nq)]])
        np.testing.assert_array_equal(r.force_cov[0][[0, 0, 1], [0, 1, 1]],
                                      row[[cols["f_cov_xx"], cols["f_cov_xy"], cols["f_cov_yy"]]])
        if r.closed_event >= 0:
            closed.append(r.closed_event)
    stream.finish()
    np.testing.assert_array_equal(stream.events()["table"], batch.events()["table"])
    events = stream.events_list()
    assert [e["t_start"] for e in events] == list(batch.events()["table"][:, 1])
    assert all(1 <= e["segment"] <= model.num_segments for e in events)
    cal = json.loads(stream.calibration_summary_json)
    assert cal["log"] == str(golden / "cal.csv") and cal["u_tolerance"] > 0
    assert closed == list(range(len(closed))) and closed  # events close in order, at least one


def test_sensitivity_is_the_clis_first_row(golden, tmp_path):
    """est.sensitivity(q) at the log's first posture and gain is softdob_estimate
    --sensitivity's first map (t = 0), and the worst direction never needs less force than
    the best. Catches another threshold, covariance or gain behind the binding."""
    settings = settings_of("learned_pole", golden)
    model = softdob.Model.load(str(golden / "model.yaml"))
    log = softdob.read_log(model, str(golden / "pole.csv"))
    est = make_estimator(model, settings)
    cli = tmp_path / "cli"
    run_cli("softdob_estimate", f"--model={golden}/model.yaml", f"--log={golden}/pole.csv",
            *[flag(k, v) for k, v in settings.items()], f"--out={cli}", "--plots=false", "--report=false",
            "--sensitivity=true", "--sensitivity_cells=5")
    want = np.loadtxt(cli / "sensitivity.csv", delimiter=",", skiprows=1, ndmin=2)
    first = want[want[:, 0] == want[0, 0]]
    gamma = np.loadtxt(cli / "estimate.csv", delimiter=",", skiprows=1, max_rows=1,
                       usecols=[est.columns.index("gamma")])
    got = est.sensitivity(log["q"][0], gamma=float(gamma), cells=5)
    assert got["columns"] == ["t", "segment", "s", "f_best", "f_worst"]
    np.testing.assert_allclose(got["table"][:, 1:], first[:, 1:], rtol=1e-12)
    assert np.all(got["table"][:, 4] >= got["table"][:, 3])


def test_posterior_and_history_are_the_clis_files(golden, tmp_path):
    """est.posterior() and est.localisation_history() are posterior.csv and
    localisation_history.csv of the same run (the golden CLI output, to its 17 digits), and
    every event's posterior masses sum to 1 with its credible set holding >= 90 % of them.
    Catches other columns, rows of another event, a posterior not normalised or a set
    below its level."""
    settings = settings_of("learned_pole", golden)
    model = softdob.Model.load(str(golden / "model.yaml"))
    log = softdob.read_log(model, str(golden / "pole.csv"))
    est = make_estimator(model, settings)
    est.run(log["t"], log["q"], log["u"])
    cli = tmp_path / "cli"
    run_cli("softdob_estimate", f"--model={golden}/model.yaml", f"--log={golden}/pole.csv",
            *[flag(k, v) for k, v in settings.items()], f"--out={cli}", "--plots=false", "--report=false")
    for name, got in (("posterior.csv", est.posterior()),
                      ("localisation_history.csv", est.localisation_history())):
        path = cli / name
        header = path.read_text().splitlines()[0].split(",")
        assert got["columns"] == header, name
        want = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        np.testing.assert_allclose(got["table"], want, rtol=1e-12, atol=1e-300, err_msg=name)
    post = est.posterior()
    c = {n: i for i, n in enumerate(post["columns"])}
    table = post["table"]
    for event in np.unique(table[:, c["event"]]):
        rows = table[table[:, c["event"]] == event]
        assert abs(rows[:, c["posterior"]].sum() - 1.0) < 1e-12
        assert rows[rows[:, c["in_set"]] == 1, c["posterior"]].sum() >= 0.9 - 1e-12
    hist = est.localisation_history()
    final = hist["table"][:, hist["columns"].index("final")]
    assert final.sum() == len(est.events_list())  # one final localisation per event


def test_calibration_from_arrays_equals_the_calibration_log(golden):
    model = softdob.Model.load(str(golden / "model.yaml"))
    cal = softdob.read_log(model, str(golden / "cal.csv"))
    settings = settings_of("constant_tips", golden)
    from_file = make_estimator(model, settings)
    del settings["calibration_log"]
    from_arrays = make_estimator(model, dict(settings, calibration=(cal["t"], cal["q"], cal["u"])))
    assert from_arrays.covariance_json == from_file.covariance_json
    assert from_file.has_detection


def test_bad_input_raises_value_error_with_the_clis_message(golden, tmp_path):
    model = softdob.Model.load(str(golden / "model.yaml"))
    with pytest.raises(ValueError, match="unknown setting 'gamma'.*gamma0"):
        softdob.Estimator(model, gamma=3.0)
    with pytest.raises(ValueError, match="setting 'gamma0': wrong type"):
        softdob.Estimator(model, gamma0="fast")
    with pytest.raises(ValueError, match="setting 'localise': wrong type"):
        softdob.Estimator(model, localise=1)
    with pytest.raises(ValueError, match="--observer: expected constant or variable or learned or momentum, got 'foo'"):
        softdob.Estimator(model, observer="foo")
    with pytest.raises(ValueError, match="--gp: --observer=learned needs a GP file"):
        softdob.Estimator(model, observer="learned")
    with pytest.raises(ValueError, match="--point"):
        softdob.Estimator(model, point="7:1")
    est = softdob.Estimator(model)
    with pytest.raises(ValueError, match="q: expected 9 values"):
        est.update(0.0, np.zeros(3), np.zeros(model.nu))
    with pytest.raises(ValueError, match=r"Q: expected shape \(2, 9\)"):
        est.run(np.array([0.0, 0.01]), np.zeros((2, 8)), np.zeros((2, model.nu)))
    bad = tmp_path / "bad.csv"
    text = (golden / "pole.csv").read_text().splitlines()
    text[3] = text[3].replace(",", ",x", 1)
    bad.write_text("\n".join(text) + "\n")
    with pytest.raises(ValueError, match=rf"{bad}:4"):
        softdob.read_log(model, str(bad))
    with pytest.raises(ValueError, match="give one of"):
        softdob.Estimator(model, calibration_log=str(golden / "cal.csv"), covariance="x.json")


def test_a_rejected_sample_holds_the_estimate(golden):
    model = softdob.Model.load(str(golden / "model.yaml"))
    est = softdob.Estimator(model, observer="constant", gamma0=2.0)
    q, u = np.zeros(model.nq), np.zeros(model.nu)
    first = est.update(0.0, q + 1e-3, u)
    ok = est.update(0.01, q + 2e-3, u)
    held = est.update(0.02, np.full(model.nq, np.nan), u)
    assert first.status == "ok" and ok.status == "ok"
    assert held.status != "ok"
    np.testing.assert_array_equal(held.tau_hat, ok.tau_hat)
    assert held.tau_cov is None  # no covariance model: no covariance, no detection


def test_the_examples_run_and_batch_writes_the_clis_estimate(golden, tmp_path):
    import os
    import subprocess
    import sys
    from conftest import SOURCE
    flags = [f"--model={golden}/model.yaml", f"--log={golden}/pole.csv", "--observer=learned", "--gamma0=0.5",
             f"--gp={golden}/gp.yaml", "--gp_input=u", "--point=3:1", f"--calibration_log={golden}/cal.csv",
             "--calibration_motion=false"]
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    examples = SOURCE / "examples" / "python"
    subprocess.run([sys.executable, str(examples / "batch.py"), *flags, f"--out={tmp_path}/py"], check=True, env=env)
    run_cli("softdob_estimate", *flags, f"--out={tmp_path}/cli", "--plots=false", "--report=false")
    assert filecmp.cmp(tmp_path / "py" / "estimate.csv", tmp_path / "cli" / "estimate.csv", shallow=False)
    stream = subprocess.run([sys.executable, str(examples / "stream.py"), *flags], check=True, env=env,
                            capture_output=True, text=True).stdout
    # The cut pole log's three pushes: the change test declares the last two (the first begins
    # 0.63 s into the log, before its first reference window).
    assert stream.count("contact declared") == 2 and "segment" in stream
    bad = subprocess.run([sys.executable, str(examples / "batch.py"), *flags, "--gamma0=fast"], env=env,
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "setting 'gamma0': wrong type" in bad.stderr


def test_a_gp_saved_with_its_input_record_drives_the_learned_observer(golden, tmp_path):
    model = softdob.Model.load(str(golden / "model.yaml"))
    cal = softdob.read_log(model, str(golden / "cal.csv"))
    scale = np.full(model.nu, 1e-5)  # 1 / (10 kPa): u in the GP's input
    gp = softdob.GP(restarts=1)
    gp.fit(cal["u"][::20] * scale, 0.01 * np.sin(cal["u"][::20, :model.nq] * 1e-4))
    path = str(tmp_path / "gp.yaml")
    gp.save(path, input_kind="u", input_scale=list(scale))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a recorded input: no "no input record" warning
        est = softdob.Estimator(model, observer="learned", gamma0=0.5, gp=path)
    r = est.update(0.0, cal["q"][0], cal["u"][0])
    assert r.status == "ok"
    with pytest.raises(ValueError, match="input.kind"):
        softdob.Estimator(model, observer="learned", gamma0=0.5, gp=path, gp_input="q")
    with pytest.raises(ValueError, match="input_scale: expected 12 values"):
        gp.save(path, input_kind="u", input_scale=[1.0])


def test_paths_may_be_pathlib_paths(golden, tmp_path):
    model = softdob.Model.load(golden / "model.yaml")
    est = softdob.Estimator(model, observer="constant", gamma0=2.0, calibration_log=golden / "cal.csv",
                            calibration_motion=False)
    assert est.has_detection
    log = softdob.read_log(model, golden / "pole.csv")
    softdob.write_csv(tmp_path / "t.csv", ["t"], log["t"])
    assert (tmp_path / "t.csv").read_text().startswith("t\n0\n")
    with pytest.raises(ValueError, match="setting 'covariance': expected a path"):
        softdob.Estimator(model, covariance=3)


# A 2-segment arm without gravity (G = 0) fed u = 0 (A u = 0): on the quasi-static model (2),
# D q' = -K q + tau_ext, a log q(t) = q0 + v t is the response to tau_ext(t) = D v + K q(t),
# a step at t = 0 (q0, v = 0: the arm held at q0 from t = 0) plus a ramp (v != 0).
CLOSED_FORM_MODEL = """name: closed_form
segments:
  - {rest_length: 0.1, radius: 0.01, mass: 0.05, elongation: false}
  - {rest_length: 0.1, radius: 0.01, mass: 0.05, elongation: false}
stiffness:
  diagonal: [100, 150, 200, 250]
damping:
  diagonal: [3, 5, 7, 9]
gravity: [0, 0, 0]
actuation:
  model: paired_torques
"""


@pytest.mark.parametrize("ramp", [False, True])
def test_constant_gain_observer_follows_its_closed_form(tmp_path, ramp):
    """Eq. (11) against a value derived here, not by the C++: tau_hat' = gamma (tau_ext - tau_hat)
    (docs/paper.md, Theorem 1) from tau_hat(0) = 0. For tau_ext = a + b t the solution is
        tau_hat(t) = a + b t - b / gamma - (a - b / gamma) exp(-gamma t),
    with a = D v + K q0, b = K v; for v = 0 it is eq. (7), tau_ext (1 - exp(-gamma t)). With q
    linear between samples, G = 0 and u = 0 the observer's first-order-hold step is the exact
    solution over each step (disturbance_observer.h), so the estimate is the closed form to
    rounding at any, here irregular, sample times (~3 s: 6 time constants, so the comparison
    covers the convergence). Catches a wrong gain or sign in the exponential, D or K mixed up
    or dropped (a and b change), the zero-order hold used for the default first-order one
    (measured: 1e-3 of max |tau| on the ramp) and a sample interval taken as constant."""
    path = tmp_path / "model.yaml"
    path.write_text(CLOSED_FORM_MODEL)
    model = softdob.Model.load(path)
    K, D = np.diag([100.0, 150, 200, 250]), np.diag([3.0, 5, 7, 9])
    np.testing.assert_array_equal(model.stiffness, K)  # the file read as written
    np.testing.assert_array_equal(model.damping, D)
    gamma = 2.0
    q0 = np.array([4e-3, -3e-3, 2e-3, 5e-3])
    v = np.array([1e-3, 2e-3, -1.5e-3, 5e-4]) if ramp else np.zeros(4)
    rng = np.random.default_rng(7)
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.005, 0.015, 300))])  # ~3 s, irregular
    a, b = D @ v + K @ q0, K @ v
    expected = a + np.outer(t, b) - b / gamma - np.outer(np.exp(-gamma * t), a - b / gamma)
    est = softdob.Estimator(model, observer="constant", gamma0=gamma)
    got = np.array([est.update(tk, q0 + v * tk, np.zeros(model.nu)).tau_hat for tk in t])
    # Rounding only: measured max |error| / max |tau| 8.9e-16 (step) and 9.9e-16 (ramp); 1e-10
    # leaves room for another CPU's rounding and is 1e7 below the zero-order hold's error.
    scale = np.abs(expected).max()
    assert np.abs(got - expected).max() <= 1e-10 * scale, np.abs(got - expected).max() / scale
