"""Figures of bikesim runs (matplotlib, Agg): a trial overview, the paper's Fig. 3 (the virtual rig against the
Whipple model alone) and the eigenvalues of the roll/steer system against speed with the weave and capsize speeds.

Every function draws into a new figure of figsize inches and returns it; save it with fig.savefig(path, dpi=...).
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DEG = 180.0 / np.pi


def _perturbation_spans(df):
    """(t_start, t_end) of every run of non-zero T_phi (roll pulses) and of steer pulses listed in events."""
    spans = []
    events = df.attrs.get("events")
    dt = float(np.median(np.diff(df["t_s"].to_numpy()))) if len(df) > 1 else 0.001
    if events is not None and len(events):
        for _, e in events[events["kind"] == "perturbation"].iterrows():
            n = 0
            for kv in str(e["detail"]).split(";"):
                if kv.startswith("duration_cycles="):
                    n = int(kv.split("=", 1)[1])
            spans.append((float(e["t_s"]), float(e["t_s"]) + n * dt, e["name"]))
        return spans
    on = df["T_phi_Nm"].to_numpy() != 0
    edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(int), [0]])))
    t = df["t_s"].to_numpy()
    for a, b in zip(edges[::2], edges[1::2]):
        spans.append((t[a], t[b - 1] + dt, "roll"))
    return spans


def trial_overview(df, title=None, figsize=(10, 8)):
    """phi and delta, T_delta (and the sensor torque), the perturbation torques and the speed against time, with the
    perturbations shaded and the markers as vertical lines."""
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=figsize, constrained_layout=True)
    t = df["t_s"].to_numpy()
    axes[0].plot(t, df["phi_rad"] * DEG, label="roll φ")
    axes[0].plot(t, df["delta_rad"] * DEG, label="steer δ")
    axes[0].set_ylabel("angle [deg]")
    axes[1].plot(t, df["T_delta_Nm"], label="T_δ (virtual)")
    axes[1].plot(t, df["T_sensor_Nm"], label="T_S (sensor)", alpha=0.7)
    axes[1].set_ylabel("steer torque [N m]")
    axes[2].plot(t, df["T_phi_Nm"], label="T_φ (roll pulse)", color="C3")
    axes[2].set_ylabel("perturbation [N m]")
    axes[3].plot(t, df["v_mps"], label="v", color="C2")
    axes[3].set_ylabel("speed [m/s]")
    axes[3].set_xlabel("t [s]")
    for a, b, name in _perturbation_spans(df):
        for ax in axes:
            ax.axvspan(a, b, color="C3" if name == "roll" else "C4", alpha=0.15, lw=0)
    events = df.attrs.get("events")
    if events is not None and len(events):
        for _, m in events[events["kind"] == "marker"].iterrows():
            for ax in axes:
                ax.axvline(float(m["t_s"]), color="k", lw=0.8, ls=":")
            axes[0].annotate(m["name"], (float(m["t_s"]), 1.0), xycoords=("data", "axes fraction"), rotation=90,
                             va="top", ha="right", fontsize=7)
        fallen = events[(events["kind"] == "state") & (events["name"].isin(["FALLEN", "FAULT"]))]
        for _, s in fallen.iterrows():
            for ax in axes:
                ax.axvline(float(s["t_s"]), color="r", lw=1.0)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    run = df.attrs.get("run") or {}
    if title is None:
        protocol = run.get("protocol", {}).get("name", "")
        title = " · ".join(x for x in [protocol, run.get("subject", ""), run.get("kind", "")] if x) or "bikesim run"
    axes[0].set_title(title)
    return fig


def fig3(virtual_rig, whipple, title="Virtual rig (Fig. 3a) vs Whipple model alone (Fig. 3b)", figsize=(10, 7)):
    """The paper's Fig. 3: phi, delta, phidot, deltadot of the closed loop through the virtual rig against the Whipple
    model alone, from the same initial state (bikesim simulate --rig virtual / --rig none)."""
    fig, axes = plt.subplots(2, 2, sharex=True, figsize=figsize, constrained_layout=True)
    panels = [("phi_rad", "roll φ [deg]"), ("delta_rad", "steer δ [deg]"), ("phidot_radps", "roll rate φ̇ [deg/s]"),
              ("deltadot_radps", "steer rate δ̇ [deg/s]")]
    for ax, (column, label) in zip(axes.flat, panels):
        ax.plot(whipple["t_s"], whipple[column] * DEG, "k--", lw=1.2, label="Whipple model alone")
        ax.plot(virtual_rig["t_s"], virtual_rig[column] * DEG, "C0", lw=1.2, label="virtual rig (daemon loop)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    n = min(len(virtual_rig), len(whipple))
    rms = {c: float(np.sqrt(np.mean(((virtual_rig[c].to_numpy()[:n] - whipple[c].to_numpy()[:n]) * DEG) ** 2)))
           for c in ("phi_rad", "delta_rad")}
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"{title}\nRMS difference: φ {rms['phi_rad']:.2f}°, δ {rms['delta_rad']:.2f}°")
    return fig


def eigenvalues(model, title="Eigenvalues of the roll/steer system (benchmark bicycle)", figsize=(10, 6)):
    """Real (solid dots) and imaginary (open dots) parts of the eigenvalues against speed, from `bikesim model
    --json`, with the weave and capsize speeds and the self-stable range shaded."""
    fig, ax = plt.subplots(figsize=figsize, constrained_layout=True)
    for s in model["speeds"]:
        v = s["v"]
        for e in s["eigenvalues"]:
            ax.plot(v, e["re"], "o", color="C0", ms=3)
            if e["im"] != 0:
                ax.plot(v, abs(e["im"]), "o", mfc="none", color="C1", ms=3)
    ax.plot([], [], "o", color="C0", ms=3, label="real part")
    ax.plot([], [], "o", mfc="none", color="C1", ms=3, label="|imaginary part|")
    vw, vc = model.get("weave_speed_mps"), model.get("capsize_speed_mps")
    if vw is not None and vc is not None:
        ax.axvspan(vw, vc, color="C2", alpha=0.15, label="self-stable")
        ax.axvline(vw, color="C2", ls="--")
        ax.axvline(vc, color="C3", ls="--")
        ax.annotate(f"weave v_w = {vw:.3f} m/s", (vw, 0.02), xycoords=("data", "axes fraction"), rotation=90,
                    ha="right", fontsize=8)
        ax.annotate(f"capsize v_c = {vc:.3f} m/s", (vc, 0.02), xycoords=("data", "axes fraction"), rotation=90,
                    ha="right", fontsize=8)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_ylim(-10, 10)
    ax.set_xlabel("speed v [m/s]")
    ax.set_ylabel("eigenvalue [1/s]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    return fig
