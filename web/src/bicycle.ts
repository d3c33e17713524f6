// The bicycle drawn from the model's geometry, in the model's own axes (Meijaard et al. 2007: x forward, y right,
// z down; yaw about z, roll about x, steer about the steer axis, positive to the right), placed by a Pose.
// The caller puts the returned object under a group that maps model axes to three.js's y-up axes.
import * as THREE from "three";
import type { Geometry, Pose } from "./types";

const kTube = 0.022; // tube radius [m]

function tube(a: THREE.Vector3, b: THREE.Vector3, material: THREE.Material, radius = kTube): THREE.Mesh {
  const length = a.distanceTo(b);
  const mesh = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, length, 10), material);
  mesh.position.copy(a).add(b).multiplyScalar(0.5);
  // CylinderGeometry runs along +y: turn +y onto (b - a).
  mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), b.clone().sub(a).normalize());
  return mesh;
}

// A wheel in the x-z plane, spinning about y; spokes make the rotation visible.
function wheel(radius: number, tyre: THREE.Material, spokes: THREE.Material): THREE.Group {
  const g = new THREE.Group();
  const torus = new THREE.Mesh(new THREE.TorusGeometry(radius - 0.02, 0.02, 10, 48), tyre);
  torus.rotation.x = Math.PI / 2; // torus lies in x-y: turn it into x-z
  g.add(torus);
  for (let i = 0; i < 6; ++i) {
    const angle = (i * Math.PI) / 6;
    const d = new THREE.Vector3(Math.cos(angle), 0, Math.sin(angle)).multiplyScalar(radius - 0.03);
    g.add(tube(d.clone().negate(), d, spokes, i === 0 ? 0.012 : 0.005));
  }
  return g;
}

export class Bicycle {
  readonly object = new THREE.Group(); // at the rear contact point, yaw and roll applied
  private rearFrame = new THREE.Group(); // at the rear axle, pitch applied
  private frontFrame = new THREE.Group(); // on the steer axis, steer applied
  private rearWheel: THREE.Group;
  private frontWheel: THREE.Group;
  private steerAxis: THREE.Vector3;
  private geometry: Geometry;
  readonly riderEye: THREE.Object3D = new THREE.Object3D(); // rider's eye point, on the rear frame

  constructor(geometry: Geometry, frameColor: number) {
    this.geometry = geometry;
    const { w, c, lambda, rR, rF } = geometry;
    const frame = new THREE.MeshStandardMaterial({ color: frameColor, roughness: 0.5 });
    const dark = new THREE.MeshStandardMaterial({ color: 0x222222, roughness: 0.8 });
    const metal = new THREE.MeshStandardMaterial({ color: 0xbbbbbb, metalness: 0.6, roughness: 0.3 });
    // Points relative to the rear axle (z down; the ground is at z = rR).
    const ground = rR;
    const axisDown = new THREE.Vector3(Math.sin(lambda), 0, Math.cos(lambda));
    const axisAt = (height: number) =>
      new THREE.Vector3(w + c, 0, ground).addScaledVector(axisDown, -height / Math.cos(lambda));
    this.steerAxis = axisDown;
    const bb = new THREE.Vector3(0.42 * w, 0, ground - 0.28);
    const seat = new THREE.Vector3(0.25 * w, 0, ground - 0.95);
    const headBottom = axisAt(2 * rF + 0.05);
    const headTop = axisAt(2 * rF + 0.2);
    this.rearFrame.add(tube(new THREE.Vector3(), bb, frame)); // chain stay
    this.rearFrame.add(tube(new THREE.Vector3(), seat.clone().lerp(bb, 0.25), frame)); // seat stay
    this.rearFrame.add(tube(bb, seat, frame, 0.026)); // seat tube
    this.rearFrame.add(tube(seat.clone().lerp(bb, 0.2), headTop, frame, 0.026)); // top tube
    this.rearFrame.add(tube(bb, headBottom, frame, 0.03)); // down tube
    this.rearFrame.add(tube(headBottom, headTop, frame, 0.032)); // head tube
    const saddle = new THREE.Mesh(new THREE.BoxGeometry(0.26, 0.12, 0.05), dark);
    saddle.position.copy(seat).add(new THREE.Vector3(0, 0, -0.03));
    this.rearFrame.add(saddle);
    this.rearWheel = wheel(rR, dark, metal);
    this.rearFrame.add(this.rearWheel);
    this.riderEye.position.set(0.45 * w, 0, ground - 1.65);
    this.rearFrame.add(this.riderEye);

    // Front frame: fork, steerer and handlebar, built around the steer axis through headBottom.
    const frontAxle = new THREE.Vector3(w, 0, ground - rF);
    this.frontFrame.position.copy(headBottom);
    const local = (p: THREE.Vector3) => p.clone().sub(headBottom);
    const barCenter = axisAt(2 * rF + 0.32);
    for (const side of [-0.055, 0.055]) {
      const off = new THREE.Vector3(0, side, 0);
      this.frontFrame.add(tube(local(headBottom).add(off), local(frontAxle).add(off), frame, 0.016));
    }
    this.frontFrame.add(tube(local(headBottom), local(barCenter), metal, 0.016)); // steerer + stem
    this.frontFrame.add(tube(local(barCenter).setY(-0.3), local(barCenter).setY(0.3), dark, 0.016)); // handlebar
    this.frontWheel = wheel(rF, dark, metal);
    this.frontWheel.position.copy(local(frontAxle));
    this.frontFrame.add(this.frontWheel);
    this.rearFrame.add(this.frontFrame);
    this.object.add(this.rearFrame);
  }

  // Rear contact at (x, y) on the ground; z-x-y body rotation (yaw, roll, pitch) as in Moore (2012), where the
  // pitch equals lambda at zero roll and steer: the upright drawing is rotated by (pitch - lambda) about the axle.
  setPose(p: Pose): void {
    const { rR, rF, lambda } = this.geometry;
    this.object.position.set(p.x_m, p.y_m, 0);
    this.object.quaternion.setFromEuler(new THREE.Euler(p.roll_rad, 0, p.yaw_rad, "ZXY"));
    this.rearFrame.position.set(0, 0, -rR);
    this.rearFrame.quaternion.setFromAxisAngle(new THREE.Vector3(0, 1, 0), p.pitch_rad - lambda);
    this.frontFrame.quaternion.setFromAxisAngle(this.steerAxis, p.steer_rad);
    // Rolling forward turns a wheel negatively about +y (z down); both wheels cover the same distance.
    this.rearWheel.quaternion.setFromAxisAngle(new THREE.Vector3(0, 1, 0), -p.rear_wheel_angle_rad);
    this.frontWheel.quaternion.setFromAxisAngle(new THREE.Vector3(0, 1, 0), (-p.rear_wheel_angle_rad * rR) / rF);
  }
}

// Model axes (x forward, y right, z down) -> three.js (x, y up, z): (x, y, z) -> (x, -z, y), a proper rotation.
export function modelToThree(): THREE.Matrix4 {
  return new THREE.Matrix4().set(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1);
}
