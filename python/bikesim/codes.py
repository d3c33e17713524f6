"""The named codes of docs/codes.md: states, faults and rig-health bits (the same names as bikesimctl and run.json).

A run folder's run.json carries its own copy ("codes"); read_run() uses that one, so old runs keep their names.
"""

STATE_CODES = {
    0: "INIT",
    1: "CONFIGURING",
    2: "READY",
    3: "RUNNING",
    4: "PAUSED",
    5: "FALLEN",
    6: "FAULT",
    7: "STOPPED",
}

FAULT_CODES = {
    0: "none",
    1: "stale rig data",
    2: "drive fault",
    3: "non-finite state",
    4: "steer beyond end-stop",
    5: "consecutive overruns",
    6: "rig fault",
    7: "enable failed",
}

RIG_HEALTH_BITS = {
    1 << 0: "steer_angle_stale",
    1 << 1: "steer_torque_stale",
    1 << 2: "speed_stale",
    1 << 3: "drive_fault",
    1 << 4: "drive_not_enabled",
    1 << 5: "bus_error",
    1 << 6: "tx_overflow",
    1 << 7: "node_lost",
    1 << 8: "sensor_out_of_range",
}


def rig_health_names(bits, table=None):
    """'ok' for 0, else the names of the set bits joined by '|' (as bikesimctl prints them)."""
    table = RIG_HEALTH_BITS if table is None else table
    bits = int(bits)
    if bits == 0:
        return "ok"
    names = []
    for i in range(64):
        bit = 1 << i
        if bits & bit:
            names.append(table.get(bit, f"bit_{i}"))
    return "|".join(names)


def codes_from_run_json(codes):
    """The (state, fault, rig_health) tables of run.json's "codes" object, keys as ints."""
    if not codes:
        return STATE_CODES, FAULT_CODES, RIG_HEALTH_BITS
    conv = lambda d: {int(k): v for k, v in d.items()}  # noqa: E731
    return conv(codes["state"]), conv(codes["fault_code"]), conv(codes["rig_health_bits"])
