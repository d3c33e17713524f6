"""bikesim: read and plot bikesim recordings and run folders, and read the live state ring.

    import bikesim
    df = bikesim.read_run("S01-roll")        # a run folder: cycles.csv + events.csv + run.json
    df = bikesim.read_csv("run.csv")          # a bare recording (bikesimctl record / bikesim simulate)
    ring = bikesim.Ring()                     # /run/bikesim/state, or $BIKESIM_RING
    sample = ring.latest()

Pure Python on numpy, pandas and matplotlib (Debian: python3-numpy python3-pandas python3-matplotlib).
"""

from .codes import FAULT_CODES, RIG_HEALTH_BITS, STATE_CODES, rig_health_names
from .io import COLUMNS, INTEGER_COLUMNS, read_csv, read_events, read_run
from .ring import Ring, RingError

__all__ = [
    "COLUMNS",
    "INTEGER_COLUMNS",
    "FAULT_CODES",
    "RIG_HEALTH_BITS",
    "STATE_CODES",
    "Ring",
    "RingError",
    "read_csv",
    "read_events",
    "read_run",
    "rig_health_names",
]
__version__ = "0.1.0"
