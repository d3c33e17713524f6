"""bikesim.plot and the bikesim-plot command: the figures exist, are non-empty and have the requested size."""

import os
import struct
import subprocess
import sys

import pytest

import bikesim
from bikesim import plot

PLOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "bikesim-plot")


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])


def run_plot(*args):
    env = dict(os.environ, PYTHONPATH=os.path.join(os.path.dirname(PLOT)))
    return subprocess.run([sys.executable, PLOT, *map(str, args)], capture_output=True, text=True, env=env)


def test_trial_overview_png_svg_pdf(reference_run, tmp_path):
    for suffix in ("png", "svg", "pdf"):
        out = tmp_path / f"overview.{suffix}"
        r = run_plot(reference_run, "--out", out, "--size-in", 9, 6, "--dpi", 80)
        assert r.returncode == 0, r.stderr
        assert out.stat().st_size > 5000
    assert png_size(tmp_path / "overview.png") == (720, 480)
    assert (tmp_path / "overview.svg").read_text().lstrip().startswith("<?xml")
    assert (tmp_path / "overview.pdf").read_bytes()[:5] == b"%PDF-"


def test_fig3_and_eigenvalues(fig3_runs, model_json, tmp_path):
    out = tmp_path / "fig3.png"
    r = run_plot("--fig3", fig3_runs["virtual"], fig3_runs["none"], "--out", out)
    assert r.returncode == 0, r.stderr
    assert png_size(out) == (1000, 700)
    out = tmp_path / "eig.png"
    r = run_plot("--eigenvalues", model_json, "--out", out)
    assert r.returncode == 0, r.stderr
    assert png_size(out) == (1000, 600)


def test_plot_functions_return_figures(fig3_runs):
    a, b = bikesim.read_csv(fig3_runs["virtual"]), bikesim.read_csv(fig3_runs["none"])
    fig = plot.fig3(a, b)
    assert "RMS difference" in fig._suptitle.get_text()
    assert len(fig.axes) == 4


def test_bad_arguments_exit_2(reference_run, tmp_path):
    r = run_plot(reference_run, "--out", tmp_path / "x.bmp")
    assert r.returncode == 2 and "must end in one of .png, .svg, .pdf" in r.stderr
    existing = tmp_path / "keep.png"
    existing.write_bytes(b"keep")
    r = run_plot(reference_run, "--out", existing)
    assert r.returncode == 2 and "exists" in r.stderr
    assert existing.read_bytes() == b"keep"
    r = run_plot(tmp_path / "missing-dir.csv", "--out", tmp_path / "y.png")
    assert r.returncode == 2 and "missing-dir.csv" in r.stderr
