// Samples as the bridge sends them (bikesim/pose, bikesim/status, bikesim/cycle) and as a replay produces them.
export interface Pose {
  rig_id: string;
  stamp_ns: number; // as a JS number (ms precision is what the display needs; exact value kept in stampNs)
  cycle: number;
  x_m: number;
  y_m: number;
  pitch_rad: number;
  yaw_rad: number;
  roll_rad: number;
  steer_rad: number;
  rear_wheel_angle_rad: number;
  speed_mps: number;
}

export interface Status {
  rig_id: string;
  state_name: string;
  fault_code: number;
  fault_text: string;
  speed_mps: number;
  cycles: number;
  bridge_dropped_messages?: number;
}

export interface ChartPoint {
  t_s: number; // seconds, on the sample clock
  phi_rad: number;
  delta_rad: number;
  T_delta_Nm: number | null;
  deltadot_cmd_radps: number | null;
}

// The model's geometry (Meijaard et al. 2007, Table 1): wheelbase w, trail c, steer-axis tilt lambda, wheel radii.
export interface Geometry {
  w: number;
  c: number;
  lambda: number;
  rR: number;
  rF: number;
}

// The benchmark bicycle (Meijaard et al. 2007, Table 1), used when the server sends no geometry.
export const kBenchmarkGeometry: Geometry = { w: 1.02, c: 0.08, lambda: Math.PI / 10, rR: 0.3, rF: 0.35 };
