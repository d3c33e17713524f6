// Samples of one bicycle on the source's clock, and the pose at any instant between them (linear), so that the
// display's frame rate (60, 144 Hz) does not show the 120 Hz steps.
import type { Pose } from "./types";

interface Timed {
  t_ms: number; // sample clock (stamp_ns / 1e6)
  pose: Pose;
}

export class PoseBuffer {
  private samples: Timed[] = [];
  newestReceived = 0; // local performance.now() of the newest sample
  newestStamp_ms = 0;

  push(pose: Pose, stamp_ms: number, received_ms: number): void {
    if (this.samples.length > 0 && stamp_ms <= this.samples[this.samples.length - 1].t_ms) return; // out of order
    this.samples.push({ t_ms: stamp_ms, pose });
    this.newestReceived = received_ms;
    this.newestStamp_ms = stamp_ms;
    while (this.samples.length > 2 && this.samples[0].t_ms < stamp_ms - 2000) this.samples.shift();
  }

  newest(): Pose | undefined {
    return this.samples.length ? this.samples[this.samples.length - 1].pose : undefined;
  }

  // Pose at sample time t_ms; holds the newest sample past the end (never extrapolates).
  at(t_ms: number): Pose | undefined {
    const s = this.samples;
    if (s.length === 0) return undefined;
    if (t_ms >= s[s.length - 1].t_ms) return s[s.length - 1].pose;
    if (t_ms <= s[0].t_ms) return s[0].pose;
    let i = s.length - 2;
    while (i > 0 && s[i].t_ms > t_ms) --i;
    const a = s[i];
    const b = s[i + 1];
    return lerpPose(a.pose, b.pose, (t_ms - a.t_ms) / (b.t_ms - a.t_ms));
  }
}

export function lerpPose(a: Pose, b: Pose, f: number): Pose {
  const mix = (x: number, y: number) => x + (y - x) * f;
  return {
    ...b,
    x_m: mix(a.x_m, b.x_m),
    y_m: mix(a.y_m, b.y_m),
    pitch_rad: mix(a.pitch_rad, b.pitch_rad),
    yaw_rad: mix(a.yaw_rad, b.yaw_rad),
    roll_rad: mix(a.roll_rad, b.roll_rad),
    steer_rad: mix(a.steer_rad, b.steer_rad),
    rear_wheel_angle_rad: mix(a.rear_wheel_angle_rad, b.rear_wheel_angle_rad),
    speed_mps: mix(a.speed_mps, b.speed_mps),
  };
}

// Offset between the sample clock and performance.now(): the largest (stamp - receipt) seen over the last
// seconds, i.e. the fastest delivery, so that network jitter does not move the display time.
export class ClockOffset {
  private best = -Infinity;
  private bestAt = 0;

  update(stamp_ms: number, received_ms: number): void {
    const offset = stamp_ms - received_ms;
    if (offset > this.best || received_ms - this.bestAt > 3000) {
      this.best = offset;
      this.bestAt = received_ms;
    }
  }

  sampleTime(now_ms: number): number {
    return now_ms + this.best;
  }
}
