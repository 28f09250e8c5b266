"""The GP from Python: regression, variance, batch = single, append, save/load bit for bit."""
import numpy as np
import pytest

import softdob


def data(n=40, seed=1):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-2, 2, (n, 2))
    Y = np.column_stack([np.sin(X[:, 0]) + 0.5 * X[:, 1], np.cos(X[:, 1])]) + rng.normal(0, 0.01, (n, 2))
    return X, Y


@pytest.fixture
def gp():
    g = softdob.GP(kernel="se", mean="constant", restarts=2, seed=7)
    X, Y = data()
    summary = g.fit(X, Y)
    assert summary["success"]
    return g


def test_fit_interpolates_and_is_uncertain_far_away(gp):
    Xt = np.random.default_rng(2).uniform(-1.5, 1.5, (20, 2))
    mean, var = gp.predict(Xt)
    truth = np.column_stack([np.sin(Xt[:, 0]) + 0.5 * Xt[:, 1], np.cos(Xt[:, 1])])
    assert np.sqrt(np.mean((mean - truth) ** 2)) < 0.05  # 40 noisy samples of smooth functions (noise 0.01)
    far_mean, far_var = gp.predict(np.array([30.0, -30.0]))
    assert np.all(far_var > 100 * var.max(axis=0))  # far from the data: the prior's variance


def test_batch_predict_equals_single_predicts(gp):
    Xt = np.random.default_rng(3).uniform(-2, 2, (7, 2))
    mean, var = gp.predict(Xt)
    for i, x in enumerate(Xt):
        m, v = gp.predict(x)
        np.testing.assert_array_equal(m, mean[i])
        np.testing.assert_array_equal(v, var[i])


def test_append_conditions_on_the_new_sample(gp):
    x = np.array([1.9, 1.9])
    before_m, before_v = gp.predict(x)
    gp.append(x, np.array([5.0, 5.0]))
    after_m, after_v = gp.predict(x)
    assert gp.num_samples == 41
    assert np.all(after_v < before_v)
    assert np.all(np.abs(after_m - 5.0) < np.abs(before_m - 5.0))


def test_save_and_load_predict_bit_for_bit(gp, tmp_path):
    path = str(tmp_path / "gp.yaml")
    gp.save(path)
    loaded = softdob.GP.load(path)
    Xt = np.random.default_rng(4).uniform(-2, 2, (5, 2))
    for a, b in zip(gp.predict(Xt), loaded.predict(Xt)):
        np.testing.assert_array_equal(a, b)
    assert loaded.input_dim == 2 and loaded.output_dim == 2
    assert len(loaded.hyperparameters) == 2 and loaded.hyperparameters[0]["length_scales"].shape == (2,)


def test_bad_input_is_a_value_error(gp, tmp_path):
    with pytest.raises(ValueError, match="x: expected 2 values"):
        gp.predict(np.zeros(3))
    with pytest.raises(ValueError):
        gp.predict(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="no data"):
        softdob.GP().predict(np.zeros(2))
    with pytest.raises(ValueError, match="kernel"):
        softdob.GP(kernel="rbf")
    with pytest.raises(ValueError, match="missing.yaml"):
        softdob.GP.load(str(tmp_path / "missing.yaml"))
