"""bikesim-plot: figures of bikesim runs.

  bikesim-plot RUN_DIR --out overview.png             trial overview of a run folder (φ, δ, T_δ, speed, pulses, markers)
  bikesim-plot FILE.csv --out overview.svg            the same for a bare recording
  bikesim-plot --fig3 VIRTUAL.csv WHIPPLE.csv --out fig3.png    the paper's Fig. 3
  bikesim-plot --eigenvalues MODEL.json --out eig.pdf           from `bikesim model --json`

The format follows the --out suffix (.png, .svg, .pdf). Exit 2 on bad arguments or unreadable input.
"""

import argparse
import json
import os
import sys

from . import io, plot

FORMATS = (".png", ".svg", ".pdf")


def _parser():
    p = argparse.ArgumentParser(prog="bikesim-plot", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("inputs", nargs="*", help="a run folder or a CSV recording")
    kind = p.add_mutually_exclusive_group()
    kind.add_argument("--fig3", nargs=2, metavar=("VIRTUAL_CSV", "WHIPPLE_CSV"), help="the paper's Fig. 3")
    kind.add_argument("--eigenvalues", metavar="MODEL_JSON", help="eigenvalues vs speed (bikesim model --json)")
    p.add_argument("--out", required=True, help="output figure: .png, .svg or .pdf")
    p.add_argument("--size-in", nargs=2, type=float, metavar=("W", "H"), help="figure size in inches")
    p.add_argument("--dpi", type=float, default=100.0, help="resolution of a .png (default 100)")
    p.add_argument("--title", help="figure title")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    return p


def _load(path):
    if os.path.isdir(path):
        return io.read_run(path)
    return io.read_csv(path)


def main(argv=None):
    p = _parser()
    a = p.parse_args(argv)
    if not a.out.lower().endswith(FORMATS):
        p.error(f"--out {a.out}: the name must end in one of {', '.join(FORMATS)}")
    if os.path.exists(a.out) and not a.force:
        p.error(f"--out {a.out} exists; figures are never overwritten (use --force)")
    kw = {"figsize": tuple(a.size_in)} if a.size_in else {}
    if a.title:
        kw["title"] = a.title
    try:
        if a.fig3:
            if a.inputs:
                p.error("--fig3 takes its two CSV files itself; no other input")
            fig = plot.fig3(io.read_csv(a.fig3[0]), io.read_csv(a.fig3[1]), **kw)
        elif a.eigenvalues:
            if a.inputs:
                p.error("--eigenvalues takes its JSON file itself; no other input")
            with io.open_input(a.eigenvalues, "eigenvalue file (JSON)", io.MAX_JSON_BYTES) as f:
                fig = plot.eigenvalues(json.load(f), **kw)
        else:
            if len(a.inputs) != 1:
                p.error("give one run folder or CSV file (or --fig3 / --eigenvalues)")
            fig = plot.trial_overview(_load(a.inputs[0]), **kw)
    except (OSError, ValueError, KeyError) as e:
        print(f"bikesim-plot: {e}", file=sys.stderr)
        return 2
    fig.savefig(a.out, dpi=a.dpi)
    print(f"bikesim-plot: wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
