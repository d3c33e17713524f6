// The head-up display: speed, state (with the fault text), roll and steer, cycle, and link health.
import type { Pose } from "./types";

const kDeg = 180 / Math.PI;

export interface HudValues {
  rig: string;
  pose?: Pose;
  state: string;
  faultText: string;
  poseRate_hz: number;
  lastSampleAge_ms: number;
  link: string;
  dropped: number;
}

function set(id: string, text: string): void {
  const el = document.getElementById(id);
  if (el && el.textContent !== text) el.textContent = text;
}

export function updateHud(v: HudValues): void {
  set("hud-rig", v.rig);
  set("hud-state", v.state);
  document.getElementById("hud-state")?.setAttribute("data-state", v.state);
  set("hud-fault", v.state === "FAULT" ? v.faultText || "(no fault text)" : "");
  const p = v.pose;
  set("hud-speed", p ? `${p.speed_mps.toFixed(2)} m/s (${(p.speed_mps * 3.6).toFixed(1)} km/h)` : "–");
  set("hud-roll", p ? `${(p.roll_rad * kDeg).toFixed(1)}°` : "–");
  set("hud-steer", p ? `${(p.steer_rad * kDeg).toFixed(1)}°` : "–");
  set("hud-cycle", p ? String(p.cycle) : "–");
  set("hud-rate", `${v.poseRate_hz.toFixed(0)} Hz`);
  set("hud-age", Number.isFinite(v.lastSampleAge_ms) ? `${v.lastSampleAge_ms.toFixed(0)} ms` : "–");
  set("hud-link", v.link + (v.dropped > 0 ? ` (${v.dropped} dropped by the bridge)` : ""));
}
