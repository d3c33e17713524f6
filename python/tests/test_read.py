"""read_run / read_csv: every column round-trips exactly, names of codes, metadata, clear errors."""

import csv
import os

import numpy as np
import pandas as pd
import pytest

import bikesim


def raw_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_read_run_round_trips_every_column(reference_run):
    df = bikesim.read_run(reference_run)
    header, rows = raw_rows(reference_run / "cycles.csv")
    assert header == [name for name, _ in bikesim.COLUMNS]
    assert len(df) == len(rows) == 3000
    for j, name in enumerate(header):
        column = df[name].to_numpy()
        if name in bikesim.INTEGER_COLUMNS:
            assert column.dtype == np.uint64, name
            expected = np.array([int(r[j]) for r in rows], dtype=np.uint64)
            assert np.array_equal(column, expected), name
        else:
            assert column.dtype == np.float64, name
            expected = np.array([float(r[j]) for r in rows])  # Python's float() is correctly rounded
            # Bit for bit: the same doubles the simulator wrote (shortest round-trip text).
            assert np.array_equal(column.view(np.uint64), expected.view(np.uint64)), name
    assert df["t_s"].iloc[0] == 0.001 and rows[0][0] == "0.001"


def test_read_run_names_and_metadata(reference_run):
    df = bikesim.read_run(reference_run)
    assert isinstance(df["state_name"].dtype, pd.CategoricalDtype)
    assert isinstance(df["fault_name"].dtype, pd.CategoricalDtype)
    assert set(df["state_name"].unique()) == {"RUNNING"}
    assert set(df["fault_name"].unique()) == {"none"}
    run = df.attrs["run"]
    assert run["completed"] is True
    assert run["protocol"]["name"] == "python-reference"
    assert {int(k): v for k, v in run["codes"]["state"].items()} == bikesim.STATE_CODES
    assert {int(k): v for k, v in run["codes"]["fault_code"].items()} == bikesim.FAULT_CODES
    assert {int(k): v for k, v in run["codes"]["rig_health_bits"].items()} == bikesim.RIG_HEALTH_BITS
    events = df.attrs["events"]
    assert list(events.columns) == ["cycle", "t_s", "kind", "name", "detail"]
    pulses = events[events["kind"] == "perturbation"]
    assert len(pulses) == 2
    for _, p in pulses.iterrows():
        rows = df[(df["cycle"] >= p["cycle"]) & (df["cycle"] < p["cycle"] + 50)]
        assert (rows["T_phi_Nm"].abs() == 15).all()
    assert "middle" in set(events[events["kind"] == "marker"]["name"])


def test_read_csv_bare_recording(fig3_runs):
    df = bikesim.read_csv(fig3_runs["none"])
    assert len(df) == 3001
    assert df["cycle"].iloc[-1] == 3000
    assert df["t_s"].iloc[-1] == 3.0
    assert df["state_name"].iloc[0] == "RUNNING"


def test_rig_health_names():
    assert bikesim.rig_health_names(0) == "ok"
    assert bikesim.rig_health_names(1 | 4) == "steer_angle_stale|speed_stale"
    assert bikesim.rig_health_names(1 << 20) == "bit_20"


def test_errors_name_the_input(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="bad.csv: not a bikesim recording"):
        bikesim.read_csv(bad)
    with pytest.raises(FileNotFoundError, match="not a run folder"):
        bikesim.read_run(tmp_path)


def test_inputs_are_bounded_regular_files(tmp_path, fig3_runs):
    # A FIFO is refused at once (opened without blocking), not waited on; so are a directory and a device.
    fifo = tmp_path / "cycles.fifo"
    os.mkfifo(fifo)
    with pytest.raises(ValueError, match=r"cycles.fifo: recording \(CSV\) is a FIFO; allowed: a regular file"):
        bikesim.read_csv(fifo)
    with pytest.raises(ValueError, match="is a directory"):
        bikesim.read_csv(tmp_path)
    with pytest.raises(ValueError, match="/dev/zero: recording \\(CSV\\) is a device"):
        bikesim.read_csv("/dev/zero")
    # Beyond the size limit: refused before anything is parsed, naming the size and the limit.
    size = os.path.getsize(fig3_runs["none"])
    with pytest.raises(ValueError, match=f"too large \\({size} bytes\\); allowed: a regular file of at most 1000 bytes"):
        bikesim.read_csv(fig3_runs["none"], max_bytes=1000)
    assert len(bikesim.read_csv(fig3_runs["none"], max_bytes=size)) == 3001


def test_run_folder_with_a_fifo_run_json_is_refused(tmp_path):
    os.mkfifo(tmp_path / "run.json")
    with pytest.raises(ValueError, match="run.json: run.json is a FIFO"):
        bikesim.read_run(tmp_path)
