"""Fixtures of the bikesim Python tests: the build's programs (BIKESIM_BINARY_DIR, set by ctest) and runs made with
them. Nothing is skipped: a missing program is a failure."""

import json
import os
import subprocess
import sys
import uuid

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE_DIR, "python"))

BINARY_DIR = os.environ.get("BIKESIM_BINARY_DIR", os.path.join(SOURCE_DIR, "build", "dev"))


def program(relative):
    path = os.path.join(BINARY_DIR, relative)
    assert os.access(path, os.X_OK), f"{path} is missing: build it first (or set BIKESIM_BINARY_DIR)"
    return path


@pytest.fixture(scope="session")
def bikesim_bin():
    return program("tools/bikesim/bikesim")


@pytest.fixture(scope="session")
def bikesimd_bin():
    return program("daemon/bikesimd")


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("bikesim-py")


REFERENCE_PROTOCOL = """
[protocol]
name = "python-reference"
seed = 3
[[phase]]
name = "3 m/s"
duration_s = 2
speed_mps = 3
[[phase.pulse]]
axis = "roll"
amplitude_Nm = 15
duration_s = 0.05
count = 2
window_s = [0.2, 1.5]
min_gap_s = 0.3
random_sign = true
[[phase]]
name = "4 m/s"
duration_s = 1
speed_mps = 4
[[marker]]
name = "middle"
time_s = 1.5
"""


@pytest.fixture(scope="session")
def reference_run(bikesim_bin, workdir):
    """A 3 s trial offline with the balance rider: a run folder."""
    protocol = workdir / "reference.toml"
    protocol.write_text(REFERENCE_PROTOCOL)
    out = workdir / f"run-{uuid.uuid4().hex[:8]}"
    subprocess.run([bikesim_bin, "simulate", "--protocol", str(protocol), "--rider", "balance", "--out", str(out),
                    "--quiet"], check=True)
    return out


@pytest.fixture(scope="session")
def fig3_runs(bikesim_bin, workdir):
    """The paper's Fig. 3 pair: the virtual rig and the Whipple model alone from the same x0, 3 s at 5 m/s."""
    out = {}
    for rig in ("virtual", "none"):
        path = workdir / f"fig3-{rig}.csv"
        subprocess.run([bikesim_bin, "simulate", "--rig", rig, "--speed", "5", "--x0-deg", "22.72,13.15,29.94,42.86",
                        "--duration", "3", "--out", str(path), "--quiet"], check=True)
        out[rig] = path
    return out


@pytest.fixture(scope="session")
def model_json(bikesim_bin, workdir):
    path = workdir / "model.json"
    text = subprocess.run([bikesim_bin, "model", "--json", "--speeds", "0:10:0.1"], check=True, capture_output=True,
                          text=True).stdout
    path.write_text(text)
    json.loads(text)
    return path
