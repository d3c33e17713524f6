"""Reading recordings (cycles.csv / bikesimctl record / bikesim simulate) and run folders (docs/run-folder.md)."""

import json
import os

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


def read_csv(path, codes=None):
    """A recording as a DataFrame: the file's columns with their exact values (floats round-trip, integer columns as
    uint64), plus categorical state_name and fault_name columns (docs/codes.md)."""
    with open(path, newline="") as f:
        header = f.readline().strip().split(",")
    if not header or header[0] != "t_s":
        raise ValueError(f"{path}: not a bikesim recording (the header must start with t_s; got {header[:3]})")
    unknown = [h for h in header if h not in dict(COLUMNS)]
    dtypes = {k: v for k, v in _dtypes(header).items() if k not in unknown}
    # round_trip: pandas' default float parser can be 1 ulp off; the files hold the shortest round-trip form.
    df = pd.read_csv(path, dtype=dtypes, float_precision="round_trip")
    return _add_names(df, codes)


def read_events(path):
    """events.csv of a run folder: cycle, t_s, kind, name, detail (docs/run-folder.md)."""
    ev = pd.read_csv(path, dtype={"cycle": np.uint64, "t_s": np.float64, "kind": str, "name": str, "detail": str},
                     keep_default_na=False, float_precision="round_trip")
    ev["kind"] = ev["kind"].astype("category")
    return ev


def read_run(path):
    """A run folder (bikesim simulate --protocol, bikesim sweep, bikesimctl trial run) as the DataFrame of
    cycles.csv; df.attrs["run"] is run.json, df.attrs["events"] the DataFrame of events.csv."""
    run_json = os.path.join(path, "run.json")
    if not os.path.isfile(run_json):
        raise FileNotFoundError(f"{path}: not a run folder (no run.json)")
    with open(run_json) as f:
        run = json.load(f)
    df = read_csv(os.path.join(path, "cycles.csv"), codes=run.get("codes"))
    events_csv = os.path.join(path, "events.csv")
    df.attrs["run"] = run
    df.attrs["events"] = read_events(events_csv) if os.path.isfile(events_csv) else None
    df.attrs["path"] = os.path.abspath(path)
    return df
