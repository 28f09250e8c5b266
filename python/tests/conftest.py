"""Shared fixtures of the Python module's tests (run by ctest as python_pytest, with
PYTHONPATH at the build tree's package and SOFTDOB_SOURCE_DIR / SOFTDOB_BUILD_DIR set)."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("SOFTDOB_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD = pathlib.Path(os.environ.get("SOFTDOB_BUILD_DIR", SOURCE / "build"))
GOLDEN = SOURCE / "tests" / "data" / "estimate_golden"


@pytest.fixture
def golden():
    """The inputs of the estimate goldens (tests/data/estimate_golden: a cut of the demo's
    twin logs of the paper's arm, its identified model and GP)."""
    return GOLDEN


def run_cli(tool, *args):
    """Runs a CLI of the build tree; returns the completed process (check=True)."""
    exe = {"softdob_estimate": BUILD / "estimation" / "softdob_estimate",
           "softdob_frames": BUILD / "problems" / "softdob_frames",
           "softdob_identify": BUILD / "identification" / "softdob_identify"}[tool]
    return subprocess.run([str(exe), *args], check=True, capture_output=True, text=True)
