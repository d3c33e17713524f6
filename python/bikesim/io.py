"""Reading recordings (cycles.csv / bikesimctl record / bikesim simulate) and run folders (docs/run-folder.md)."""

import json
import os
import stat

import numpy as np
import pandas as pd

from .codes import codes_from_run_json

# The columns of docs/design.md §10 in file order (core/include/bikesim/core/cycle_record.hpp), with their types.
COLUMNS = [
    ("t_s", "double"),
    ("cycle", "std::uint64_t"),
    ("v_mps", "double"),
    ("psi_rad", "double"),
    ("phi_rad", "double"),
    ("delta_rad", "double"),
    ("phidot_radps", "double"),
    ("deltadot_radps", "double"),
    ("x_m", "double"),
    ("y_m", "double"),
    ("pitch_rad", "double"),
    ("T_phi_Nm", "double"),
    ("T_delta_Nm", "double"),
    ("T_sensor_Nm", "double"),
    ("delta_meas_rad", "double"),
    ("deltadot_cmd_radps", "double"),
    ("state", "std::uint64_t"),
    ("wake_latency_us", "double"),
    ("compute_us", "double"),
    ("v_meas_mps", "double"),
    ("motor_torque_Nm", "double"),
    ("rear_wheel_angle_rad", "double"),
    ("rig_health", "std::uint64_t"),
    ("fault_code", "std::uint64_t"),
    ("command_ack", "std::uint64_t"),
    ("overruns", "std::uint64_t"),
    ("stamp_ns", "std::uint64_t"),
]
INTEGER_COLUMNS = [name for name, t in COLUMNS if t == "std::uint64_t"]


# Size limits of the inputs (as the C++ tools bound theirs): an hour at 1 kHz is about 1 GiB of cycles.csv.
MAX_CSV_BYTES = 4 << 30
MAX_EVENTS_BYTES = 256 << 20
MAX_JSON_BYTES = 64 << 20


def open_input(path, what, max_bytes, mode="r"):
    """Opens a user's input file the way bikesim's tools do: a regular file only, opened without blocking (a FIFO or
    a device never makes the caller wait), at most max_bytes. Raises ValueError naming the file and what is allowed
    (FileNotFoundError / PermissionError as they are)."""
    allowed = f"allowed: a regular file of at most {max_bytes} bytes"
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC | os.O_NOCTTY)
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = "a directory" if stat.S_ISDIR(st.st_mode) else "a FIFO" if stat.S_ISFIFO(st.st_mode) else \
                "a device" if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode) else "not a regular file"
            raise ValueError(f"{path}: {what} is {kind}; {allowed}")
        if st.st_size > max_bytes:
            raise ValueError(f"{path}: {what} is too large ({st.st_size} bytes); {allowed}")
        os.set_blocking(fd, True)
        f = os.fdopen(fd, mode, newline="" if "b" not in mode else None)
    except BaseException:
        os.close(fd)
        raise
    return f


def _dtypes(header):
    return {name: (np.uint64 if name in INTEGER_COLUMNS else np.float64) for name in header}


def _named(codes_column, table):
    """Categorical names of an integer code column; unknown codes become "code N" (never dropped)."""
    column = pd.Series(codes_column).reset_index(drop=True)
    mapping = {c: table.get(int(c), f"code {int(c)}") for c in column.unique()}
    names = column.map(mapping)
    extra = sorted(set(mapping.values()) - set(table.values()))
    return pd.Categorical(names, categories=list(table.values()) + extra)


def _add_names(df, codes=None):
    states, faults, _ = codes_from_run_json(codes)
    if "state" in df:
        df["state_name"] = _named(df["state"], states)
    if "fault_code" in df:
        df["fault_name"] = _named(df["fault_code"], faults)
    return df


def read_csv(path, codes=None, max_bytes=MAX_CSV_BYTES):
    """A recording as a DataFrame: the file's columns with their exact values (floats round-trip, integer columns as
    uint64), plus categorical state_name and fault_name columns (docs/codes.md). A regular file of at most max_bytes
    only (open_input)."""
    with open_input(path, "recording (CSV)", max_bytes) as f:
        header = f.readline(64 << 10).strip().split(",")
        if not header or header[0] != "t_s":
            raise ValueError(f"{path}: not a bikesim recording (the header must start with t_s; got {header[:3]})")
        unknown = [h for h in header if h not in dict(COLUMNS)]
        dtypes = {k: v for k, v in _dtypes(header).items() if k not in unknown}
        f.seek(0)
        # round_trip: pandas' default float parser can be 1 ulp off; the files hold the shortest round-trip form.
        df = pd.read_csv(f, dtype=dtypes, float_precision="round_trip")
    return _add_names(df, codes)


def read_events(path):
    """events.csv of a run folder: cycle, t_s, kind, name, detail (docs/run-folder.md)."""
    with open_input(path, "events file (CSV)", MAX_EVENTS_BYTES) as f:
        ev = pd.read_csv(f, dtype={"cycle": np.uint64, "t_s": np.float64, "kind": str, "name": str, "detail": str},
                         keep_default_na=False, float_precision="round_trip")
    ev["kind"] = ev["kind"].astype("category")
    return ev


def read_run(path):
    """A run folder (bikesim simulate --protocol, bikesim sweep, bikesimctl trial run) as the DataFrame of
    cycles.csv; df.attrs["run"] is run.json, df.attrs["events"] the DataFrame of events.csv."""
    run_json = os.path.join(path, "run.json")
    if not os.path.exists(run_json):
        raise FileNotFoundError(f"{path}: not a run folder (no run.json)")
    with open_input(run_json, "run.json", MAX_JSON_BYTES) as f:
        run = json.load(f)
    df = read_csv(os.path.join(path, "cycles.csv"), codes=run.get("codes"))
    events_csv = os.path.join(path, "events.csv")
    df.attrs["run"] = run
    df.attrs["events"] = read_events(events_csv) if os.path.exists(events_csv) else None
    df.attrs["path"] = os.path.abspath(path)
    return df
