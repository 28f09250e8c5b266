"""softdob: what is touching a soft robot, from its posture q and actuation u.

The C++ library (softdob._core, pybind11) from Python, NumPy arrays in and out:

    import softdob
    model = softdob.Model.load("model.yaml")
    est = softdob.Estimator(model, observer="learned", gamma0=0.5, gp="gp.yaml",
                            point="3:1", calibration_log="free.csv")
    for t, q, u in stream:                    # one mocap sample at a time
        r = est.update(t, q, u)               # r.tau_hat, r.forces, r.tau_cov, r.in_contact
    batch = est.run(t, Q, U)                  # a whole log: estimate.csv's columns and rows

Estimator and identify take softdob_estimate's and softdob_identify's flags as keyword
arguments, by the same names, with the same defaults and the same checks. Bad input raises
ValueError with the CLI's message (file:line: field: what). docs/python.md is the manual.
"""
import os

from . import _core
from ._core import (GP, Estimator, Model, UpdateResult, estimator_settings, identify_settings,
                    read_log, read_mocap, write_csv)

__all__ = ["GP", "Estimator", "Model", "UpdateResult", "estimator_settings", "identify",
           "identify_settings", "read_log", "read_mocap", "write_csv"]


def identify(model, logs, **settings):
    """softdob_identify's job: stiffness, actuation and damping from contact-free logs.

    model: a model file's path (its optional `identification:` section is read, as the CLI
    does) or a Model. logs: a list of log paths or (t, Q, U) arrays. settings: the CLI's
    flags by name (stiffness="per_segment", rest_threshold=2e-3, full_dynamics=True, ...;
    identify_settings() lists them). Returns a dict: model (the identified Model),
    parameters (name, unit, initial, value, std_error, std_error_sandwich, identifiable,
    inconsistent), warnings, summary_json (the CLI's summary.json text), seconds.
    """
    model_file = ""
    if isinstance(model, (str, os.PathLike)):
        model_file = os.fspath(model)
        model = Model.load(model_file)
    if isinstance(logs, (str, os.PathLike, tuple)):
        logs = [logs]
    return _core._identify(model, list(logs), model_file, **settings)
