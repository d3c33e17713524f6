// Replay of a recorded CSV: `bikesimctl record` / `bikesim simulate` (t_s, x_m, y_m, psi_rad, phi_rad, delta_rad,
// pitch_rad, rear_wheel_angle_rad, v_mps, ...) or a log in degrees like tests/reference/fig3a-rig-log.csv
// (t_s, yaw_deg, phi_deg, delta_deg, ...). Missing position or wheel angle is integrated from the speed.
import type { ChartPoint, Geometry, Pose } from "./types";
import { lerpPose } from "./interpolate";

export interface ReplayRow {
  t_s: number;
  pose: Pose;
  chart: ChartPoint;
  state: string;
}

const kStates = ["INIT", "CONFIGURING", "READY", "RUNNING", "PAUSED", "FALLEN", "FAULT", "STOPPED"];
const kDeg = Math.PI / 180;

export class CsvError extends Error {}

function column(header: string[], names: string[]): number {
  for (const n of names) {
    const i = header.indexOf(n);
    if (i >= 0) return i;
  }
  return -1;
}

// Throws CsvError naming the file, the line and what is expected.
export function parseReplayCsv(text: string, name: string, geometry: Geometry, defaultSpeed_mps = 5): ReplayRow[] {
  const lines = text.split(/\r?\n/).filter((l) => l.trim() !== "");
  if (lines.length < 2) throw new CsvError(`${name}: needs a header line and at least one row`);
  const header = lines[0].split(",").map((h) => h.trim());
  const col = (rad: string, deg?: string) => {
    const r = column(header, [rad]);
    if (r >= 0) return { i: r, scale: 1 };
    const d = deg ? column(header, [deg]) : -1;
    return { i: d, scale: d >= 0 ? kDeg : 1 };
  };
  const t = col("t_s");
  const yaw = col("psi_rad", "yaw_deg");
  const phi = col("phi_rad", "phi_deg");
  const delta = col("delta_rad", "delta_deg");
  for (const [c, what] of [[t, "t_s"], [phi, "phi_rad or phi_deg"], [delta, "delta_rad or delta_deg"]] as const) {
    if (c.i < 0) throw new CsvError(`${name}: no column ${what} (header: ${header.join(",")})`);
  }
  const idx = (n: string) => column(header, [n]);
  const [ix, iy, ipitch, iwheel, iv, istate, iTd, icmd, icycle] = [
    "x_m", "y_m", "pitch_rad", "rear_wheel_angle_rad", "v_mps", "state", "T_delta_Nm", "deltadot_cmd_radps", "cycle",
  ].map(idx);
  const rows: ReplayRow[] = [];
  let x = 0, y = 0, wheel = 0;
  for (let n = 1; n < lines.length; ++n) {
    const f = lines[n].split(",").map(Number);
    if (f.length !== header.length || f.some((v) => Number.isNaN(v))) {
      throw new CsvError(`${name}: line ${n + 1}: expected ${header.length} numbers`);
    }
    const t_s = f[t.i];
    const v = iv >= 0 ? f[iv] : defaultSpeed_mps;
    const yaw_rad = yaw.i >= 0 ? f[yaw.i] * yaw.scale : 0;
    if (rows.length > 0) {
      const dt = t_s - rows[rows.length - 1].t_s;
      if (!(dt > 0)) throw new CsvError(`${name}: line ${n + 1}: t_s must increase`);
      x += v * Math.cos(yaw_rad) * dt;
      y += v * Math.sin(yaw_rad) * dt;
      wheel += (v * dt) / geometry.rR;
    }
    const pose: Pose = {
      rig_id: "replay",
      stamp_ns: t_s * 1e9,
      cycle: icycle >= 0 ? f[icycle] : n - 1,
      x_m: ix >= 0 ? f[ix] : x,
      y_m: iy >= 0 ? f[iy] : y,
      pitch_rad: ipitch >= 0 ? f[ipitch] : geometry.lambda,
      yaw_rad,
      roll_rad: f[phi.i] * phi.scale,
      steer_rad: f[delta.i] * delta.scale,
      rear_wheel_angle_rad: iwheel >= 0 ? f[iwheel] : wheel,
      speed_mps: v,
    };
    const chart: ChartPoint = {
      t_s,
      phi_rad: pose.roll_rad,
      delta_rad: pose.steer_rad,
      T_delta_Nm: iTd >= 0 ? f[iTd] : null,
      deltadot_cmd_radps: icmd >= 0 ? f[icmd] : null,
    };
    const state = istate >= 0 ? (kStates[f[istate]] ?? `state ${f[istate]}`) : "REPLAY";
    rows.push({ t_s, pose, chart, state });
  }
  return rows;
}

// Playback position over the rows: advance(), seek(), the pose between rows.
export class ReplayPlayer {
  time_s: number;
  speed = 1;
  playing = true;
  row = 0; // index of the last row at or before time_s

  constructor(readonly rows: ReplayRow[]) {
    this.time_s = rows[0].t_s;
  }

  get start_s(): number { return this.rows[0].t_s; }
  get end_s(): number { return this.rows[this.rows.length - 1].t_s; }
  get done(): boolean { return this.row === this.rows.length - 1; }

  advance(dt_s: number): void {
    if (this.playing) this.seek(Math.min(this.end_s, this.time_s + dt_s * this.speed));
    if (this.done) this.playing = false;
  }

  seek(t_s: number): void {
    this.time_s = Math.max(this.start_s, Math.min(this.end_s, t_s));
    let lo = 0, hi = this.rows.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.rows[mid].t_s <= this.time_s) lo = mid; else hi = mid - 1;
    }
    this.row = lo;
  }

  pose(): Pose {
    const a = this.rows[this.row];
    const b = this.rows[Math.min(this.row + 1, this.rows.length - 1)];
    const f = b.t_s > a.t_s ? (this.time_s - a.t_s) / (b.t_s - a.t_s) : 0;
    return lerpPose(a.pose, b.pose, Math.max(0, Math.min(1, f)));
  }
}
