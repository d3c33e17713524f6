// bikesim viewer: live bicycles from bikesim-bridge (Foxglove WebSocket protocol), or a replay of a recorded CSV.
// Query options: ?ws=ws://HOST:PORT  ?camera=rider  ?interp=0 (draw the newest sample, no interpolation delay)
import * as THREE from "three";
import "uplot/dist/uPlot.min.css";
import { Bicycle, modelToThree } from "./bicycle";
import { StripCharts } from "./charts";
import { updateHud } from "./hud";
import { ClockOffset, PoseBuffer } from "./interpolate";
import { FoxgloveConnection } from "./protocol";
import { CsvError, parseReplayCsv, ReplayPlayer } from "./replay";
import { type Geometry, kBenchmarkGeometry, type Pose, type Status } from "./types";
import { buildWorld } from "./world";

const kFrameColors = [0xd62728, 0x1f77b4, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf];
const params = new URLSearchParams(location.search);
const kInterpolate = params.get("interp") !== "0";
const kInterpDelay_ms = kInterpolate ? 1.5 * (1000 / 120) : 0; // 1.5 pose periods behind the newest sample

interface Rig {
  id: string;
  bike: Bicycle;
  buffer: PoseBuffer;
  status?: Status;
  arrivals: number[]; // performance.now() of the samples of the last second
  undrawn: number[]; // stamps [ms] not yet shown by a frame (pose-to-screen latency)
}

const stats = {
  frames: 0,
  fps: 0,
  rigs: [] as string[],
  drawn_rigs: 0, // bicycles placed by a live pose in the last frame (one per rig_id)
  newest_cycle: {} as Record<string, number>, // rig_id -> cycle of its newest pose
  latency_ms: [] as number[], // sample stamp -> the frame that shows it (CLOCK_REALTIME both)
  interp_delay_ms: kInterpDelay_ms,
  server: "",
  statusMessages: [] as string[],
};
const replayState = { rows: 0, row: -1, done: false, error: "" };
(window as unknown as { __bikesim: unknown }).__bikesim = { stats, replay: replayState };

let geometry: Geometry = kBenchmarkGeometry;
const scene = new THREE.Scene();
buildWorld(scene);
const modelSpace = new THREE.Group();
modelSpace.matrixAutoUpdate = false;
modelSpace.matrix.copy(modelToThree());
scene.add(modelSpace);

const canvas = document.getElementById("view") as HTMLCanvasElement;
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
renderer.setPixelRatio(1);
const camera = new THREE.PerspectiveCamera(60, 1, 0.05, 500);
let cameraMode: "chase" | "rider" = params.get("camera") === "rider" ? "rider" : "chase";
const charts = new StripCharts(document.getElementById("charts")!);
const rigs = new Map<string, Rig>();
const offset = new ClockOffset();
let selectedRig = params.get("rig") ?? ""; // ?rig=ID: the camera follows that rig from its first sample
let replay: ReplayPlayer | undefined;
let replayBike: Bicycle | undefined;
let haveCycleChannel = false; // bikesim/cycle feeds the charts; without it (DDS source) the poses do

function realtime_ms(): number {
  return performance.timeOrigin + performance.now();
}

function rigFor(id: string): Rig {
  let rig = rigs.get(id);
  if (!rig) {
    const bike = new Bicycle(geometry, kFrameColors[rigs.size % kFrameColors.length]);
    modelSpace.add(bike.object);
    rig = { id, bike, buffer: new PoseBuffer(), arrivals: [], undrawn: [] };
    rigs.set(id, rig);
    stats.rigs = [...rigs.keys()];
    if (!selectedRig) selectedRig = id;
    const select = document.getElementById("rig-select") as HTMLSelectElement;
    select.add(new Option(id, id, id === selectedRig, id === selectedRig));
  }
  return rig;
}

function onPose(p: Pose): void {
  const now = performance.now();
  const stamp_ms = p.stamp_ns / 1e6;
  const rig = rigFor(p.rig_id);
  rig.buffer.push(p, stamp_ms, now);
  stats.newest_cycle[p.rig_id] = p.cycle;
  offset.update(stamp_ms, now); // sample clock vs performance.now()
  rig.arrivals.push(now);
  rig.undrawn.push(stamp_ms);
  if (rig.undrawn.length > 1000) rig.undrawn.shift();
  if (!replay && !params.get("rig") && !rigs.get(selectedRig)?.bike) selectedRig = p.rig_id;
}

function connect(): void {
  const url = params.get("ws") ?? `ws://${location.host}/`;
  if (!location.host && !params.get("ws")) return; // opened from a file: replay only
  new FoxgloveConnection(url, {
    onOpen: () => (stats.server = `connected to ${url}`),
    onClose: (reason) => {
      stats.server = `disconnected (${reason}); retrying`;
      setTimeout(connect, 1000);
    },
    onServerInfo: (info) => {
      const g = info.metadata?.bicycle_geometry;
      if (g) geometry = { ...kBenchmarkGeometry, ...JSON.parse(g) };
      stats.server = `${info.name} (${info.metadata?.source ?? "?"})`;
    },
    onStatus: (level, message) => {
      stats.statusMessages.push(message);
      if (level >= 2) console.warn(`bikesim-bridge: ${message}`);
    },
    onTime: () => {},
    onMessage: (topic, stampNs, payload) => {
      const msg = payload as Record<string, unknown>;
      if (topic === "bikesim/pose") {
        onPose({ ...(msg as unknown as Pose), stamp_ns: Number(stampNs) });
      } else if (topic === "bikesim/status") {
        rigFor(msg.rig_id as string).status = msg as unknown as Status;
      } else if (topic === "bikesim/cycle" && !replay && msg.rig_id === selectedRig) {
        haveCycleChannel = true;
        charts.add({
          t_s: msg.t_s as number,
          phi_rad: msg.phi_rad as number,
          delta_rad: msg.delta_rad as number,
          T_delta_Nm: msg.T_delta_Nm as number,
          deltadot_cmd_radps: msg.deltadot_cmd_radps as number,
        });
      }
    },
  });
}

function placeCamera(bike: Bicycle | undefined, pose: Pose | undefined): void {
  modelSpace.updateMatrixWorld(true);
  if (!bike || !pose) {
    camera.up.set(0, 1, 0);
    camera.position.set(-4.2, 1.7, 0);
    camera.lookAt(2, 0.7, 0);
    return;
  }
  if (cameraMode === "rider") {
    const eye = bike.riderEye.getWorldPosition(new THREE.Vector3());
    const q = bike.riderEye.getWorldQuaternion(new THREE.Quaternion());
    // The rider looks along the rear frame's x (forward) with its -z as up (model axes; z down).
    const forward = new THREE.Vector3(1, 0, 0).applyQuaternion(q);
    camera.up.copy(new THREE.Vector3(0, 0, -1).applyQuaternion(q));
    camera.position.copy(eye);
    camera.lookAt(eye.clone().add(forward));
    return;
  }
  // Chase: behind and above, following the heading (not the lean, so that the lean shows).
  const heading = new THREE.Vector3(Math.cos(pose.yaw_rad), 0, Math.sin(pose.yaw_rad)); // three axes
  const at = new THREE.Vector3(pose.x_m, 0, pose.y_m);
  camera.up.set(0, 1, 0);
  camera.position.copy(at).addScaledVector(heading, -4.2).add(new THREE.Vector3(0, 1.7, 0));
  camera.lookAt(at.clone().addScaledVector(heading, 2).add(new THREE.Vector3(0, 0.7, 0)));
}

let lastFrame = performance.now();
let fpsFrames = 0;
let fpsSince = performance.now();

function frame(): void {
  const now = performance.now();
  const dt_s = Math.min(0.1, (now - lastFrame) / 1000);
  lastFrame = now;
  let shown: Pose | undefined;
  let shownBike: Bicycle | undefined;
  if (replay && replayBike) {
    replay.advance(dt_s);
    shown = replay.pose();
    shownBike = replayBike;
    replayBike.setPose(shown);
  } else {
    const t = offset.sampleTime(now) - kInterpDelay_ms;
    let drawn = 0;
    for (const rig of rigs.values()) {
      const p = kInterpolate ? rig.buffer.at(t) : rig.buffer.newest();
      if (!p) continue;
      rig.bike.setPose(p);
      drawn++;
      if (rig.id === selectedRig) {
        shown = p;
        shownBike = rig.bike;
      }
    }
    stats.drawn_rigs = drawn;
  }
  if (shown && shownBike) placeCamera(shownBike, shown);
  else if (stats.frames === 0) placeCamera(undefined, undefined); // nothing yet: look down the road
  renderer.render(scene, camera);
  recordLatency(now);
  stats.frames++;
  fpsFrames++;
  if (now - fpsSince >= 1000) {
    stats.fps = (fpsFrames * 1000) / (now - fpsSince);
    fpsFrames = 0;
    fpsSince = now;
  }
  requestAnimationFrame(frame);
}

// Every sample whose time the frame just drawn has reached: stamp -> now, on CLOCK_REALTIME.
function recordLatency(now: number): void {
  if (replay) return;
  const drawn = realtime_ms();
  const t = offset.sampleTime(now) - kInterpDelay_ms;
  for (const rig of rigs.values()) {
    while (rig.undrawn.length && (!kInterpolate || rig.undrawn[0] <= t)) {
      const stamp = rig.undrawn.shift()!;
      if (stats.latency_ms.length < 200000) stats.latency_ms.push(drawn - stamp);
    }
  }
}

function hudTick(): void {
  const now = performance.now();
  if (replay) {
    const row = replay.rows[replay.row];
    replayState.row = replay.row;
    replayState.done = replay.done;
    (document.getElementById("replay-slider") as HTMLInputElement).value = String(replay.time_s);
    setText("replay-time", `${replay.time_s.toFixed(2)} / ${replay.end_s.toFixed(2)} s, row ${replay.row + 1} of ${replay.rows.length}`);
    charts.clear();
    for (let i = Math.max(0, replay.row - 10000); i <= replay.row; i += 5) charts.add(replay.rows[i].chart);
    updateHud({ rig: "replay", pose: replay.pose(), state: row.state, faultText: "", poseRate_hz: 0,
      lastSampleAge_ms: NaN, link: `replay at ${replay.speed}×`, dropped: 0 });
  } else {
    const rig = rigs.get(selectedRig);
    if (rig) {
      while (rig.arrivals.length && rig.arrivals[0] < now - 1000) rig.arrivals.shift();
      const pose = rig.buffer.newest();
      if (pose && !haveCycleChannel) {
        charts.add({ t_s: pose.stamp_ns / 1e9, phi_rad: pose.roll_rad, delta_rad: pose.steer_rad, T_delta_Nm: null, deltadot_cmd_radps: null });
      }
      updateHud({
        rig: rig.id, pose, state: rig.status?.state_name ?? "NO STATUS", faultText: rig.status?.fault_text ?? "",
        poseRate_hz: rig.arrivals.length, lastSampleAge_ms: pose ? realtime_ms() - pose.stamp_ns / 1e6 : NaN,
        link: stats.server, dropped: rig.status?.bridge_dropped_messages ?? 0,
      });
    } else {
      updateHud({ rig: "–", state: "NO DATA", faultText: "", poseRate_hz: 0, lastSampleAge_ms: NaN, link: stats.server || "not connected", dropped: 0 });
    }
  }
  charts.redraw();
  setText("hud-fps", `${stats.fps.toFixed(0)} fps`);
}

function setText(id: string, text: string): void {
  const el = document.getElementById(id);
  if (el) el.textContent = text;
}

async function openReplay(file: File): Promise<void> {
  try {
    const rows = parseReplayCsv(await file.text(), file.name, geometry);
    replay = new ReplayPlayer(rows);
    replay.speed = Number((document.getElementById("replay-speed") as HTMLSelectElement).value);
    if (!replayBike) {
      replayBike = new Bicycle(geometry, kFrameColors[0]);
      modelSpace.add(replayBike.object);
    }
    for (const rig of rigs.values()) rig.bike.object.visible = false;
    replayBike.object.visible = true;
    const slider = document.getElementById("replay-slider") as HTMLInputElement;
    slider.min = String(replay.start_s);
    slider.max = String(replay.end_s);
    slider.step = "0.001";
    slider.disabled = false;
    Object.assign(replayState, { rows: rows.length, row: 0, done: false, error: "" });
  } catch (e) {
    replayState.error = e instanceof CsvError ? e.message : String(e);
    setText("replay-time", replayState.error);
  }
}

function stopReplay(): void {
  replay = undefined;
  if (replayBike) replayBike.object.visible = false;
  for (const rig of rigs.values()) rig.bike.object.visible = true;
  charts.clear();
  setText("replay-time", "live");
}

function wireControls(): void {
  const toggle = () => {
    cameraMode = cameraMode === "chase" ? "rider" : "chase";
    setText("camera-button", `camera: ${cameraMode}`);
  };
  setText("camera-button", `camera: ${cameraMode}`);
  document.getElementById("camera-button")!.addEventListener("click", toggle);
  window.addEventListener("keydown", (e) => { if (e.key === "c") toggle(); });
  (document.getElementById("rig-select") as HTMLSelectElement).addEventListener("change", (e) => {
    selectedRig = (e.target as HTMLSelectElement).value;
    charts.clear();
  });
  (document.getElementById("replay-file") as HTMLInputElement).addEventListener("change", (e) => {
    const f = (e.target as HTMLInputElement).files?.[0];
    if (f) void openReplay(f);
  });
  (document.getElementById("replay-speed") as HTMLSelectElement).addEventListener("change", (e) => {
    if (replay) replay.speed = Number((e.target as HTMLSelectElement).value);
  });
  document.getElementById("replay-play")!.addEventListener("click", () => {
    if (!replay) return;
    if (replay.done) replay.seek(replay.start_s);
    replay.playing = !replay.playing;
  });
  document.getElementById("replay-live")!.addEventListener("click", stopReplay);
  (document.getElementById("replay-slider") as HTMLInputElement).addEventListener("input", (e) => {
    replay?.seek(Number((e.target as HTMLInputElement).value));
  });
}

function resize(): void {
  const w = window.innerWidth;
  const h = window.innerHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}

window.addEventListener("resize", resize);
resize();
wireControls();
connect();
setInterval(hudTick, 100);
requestAnimationFrame(frame);
