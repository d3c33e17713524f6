// The schema of [rig.virtual] and its sub-tables (the plain structs of
// bikesim/config/virtual_rig_config.hpp).
#include "bikesim/config/choice_names.hpp"
#include "bikesim/core/units.hpp"
#include "schema_builders.hpp"
#include "schema_tables.hpp"

namespace bikesim::config::schema_detail {

namespace {

using core::kRadPerDeg;
using VR = VirtualRigConfig;

// kind = "table" (or either array present): two arrays of equal length (1..64 points), t strictly increasing;
// this reads both keys (table_v_mps's own read does nothing).
void read_speed_table(TableReader& t, const Key& k, Config& c) {
  auto& s = c.virtual_rig.speed_profile;
  const Key& v_key = keys_of("rig.virtual.speed_profile").back();
  if (s.kind != SpeedProfileConfig::Kind::kTable && !t.has(k.name) && !t.has(v_key.name)) return;
  const auto ts = t.number_list(k.name, 1, kMaxSpeedTablePoints, k.min, k.max);
  const auto vs = t.number_list(v_key.name, ts.size(), ts.size(), v_key.min, v_key.max);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (i > 0 && !(ts[i] > ts[i - 1]))
      t.fail(k.name, fmt::format("{} after {}", ts[i], ts[i - 1]), "times must be strictly increasing");
    s.table[i] = {ts[i], vs[i]};
  }
  s.table_size = ts.size();
}

void read_nothing(TableReader&, const Key&, Config&) {}

// Relative to the config file's folder.
void read_torque_script_path(TableReader& t, const Key& k, Config& c) {
  auto& path = c.virtual_rig.rider.torque_script_path;
  path = t.has(k.name) ? resolve_relative(c.source, t.string(k.name, path)) : t.string(k.name, path);
}

const Key kVirtualRigKeys[] = {
    integer<&Config::virtual_rig, &VR::seed>(
        "seed", "", 0, 9223372036854775807,
        R"doc(Seed of every random source (torque-sensor noise). The same seed gives bit-identical runs. Change it to get independent noise realisations across repeated virtual trials.)doc"),
    number<&Config::virtual_rig, &VR::sub_step_rate_hz>(
        "sub_step_rate_hz", "Hz", 10000, 1e6,
        R"doc(Internal integration rate (semi-implicit Euler) of the rig between loop cycles. It must be high enough for the sensor spring (see `sensor_stiffness_Nm_per_rad`), and it bounds `torque_sensor.adc_rate_hz` from above. Raise it for a stiffer sensor, at a proportional CPU cost.)doc"),
};

const Key kSteeringKeys[] = {
    choice<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::coupling>(
        "coupling", kCouplingNames,
        R"doc(`"spring"`: the torque sensor is a torsional spring-damper between the two inertias, as a real sensor is. `"rigid"`: one inertia, and the sensor reads the internal torque from the dynamics. `"rigid"` is cheaper and ignores the ~43 Hz twist mode.)doc"),
    number<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::upper_inertia_kgm2>(
        "upper_inertia_kgm2", "kg·m²", kInertiaMinKgm2, kInertiaMaxKgm2,
        R"doc(Upper assembly (handlebar, stem and shaft above the sensor) about the steer axis, physical value (rig-facts.md). Keep it equal to `simulator.upper_assembly_inertia_kgm2` unless you study a mismatch.)doc"),
    number<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::motor_side_inertia_kgm2>(
        "motor_side_inertia_kgm2", "kg·m²", kInertiaMinKgm2, kInertiaMaxKgm2,
        R"doc(The rest of the steering assembly: the full assembly's 0.0828 kg·m² (rig-facts.md, without added weight) minus the upper assembly. Use 0.1942 − 0.0413 for the rig with added weight.)doc",
        {.default_note = R"((0.0828 − 0.0413))"}),
    number<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::sensor_stiffness_Nm_per_rad>(
        "sensor_stiffness_Nm_per_rad", "N·m/rad", 10, 1e6,
        R"doc(Torsional stiffness of the sensor. The default is a project choice: it puts the upper assembly's mode against a held motor side at √(k/I_u) = 270 rad/s (43 Hz). The sub-step check uses ω = √(k·(1/I_u + 1/I_m)) and h = 1/`sub_step_rate_hz`. If the check fails, the message says to raise `sub_step_rate_hz`.)doc",
        {.allowed = R"(with `"spring"` also ω·h < 0.5)"}),
    number<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::sensor_damping_Nms_per_rad>(
        "sensor_damping_Nms_per_rad", "N·m·s/rad", 0, 1e3,
        R"doc(Damping in parallel with the sensor spring. The default gives a damping ratio of 0.3 for that mode (project choice).)doc",
        {.allowed = R"(with `"spring"` also c·h·(1/I_u + 1/I_m) < 1)"}),
    number<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::bearing_friction_Nms_per_rad>(
        "bearing_friction_Nms_per_rad", "N·m·s/rad", 0, 10,
        R"doc(Viscous friction on the motor side. Add some to see how the drive's velocity loop rejects it.)doc"),
    number<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::end_stop_angle_rad>(
        "end_stop_angle_deg", "deg", 1, 180,
        R"doc(Beyond abs(steer) > this, a stiff spring-damper on the motor side (the mechanical end-stop) engages. Converted to rad. It is not cross-checked against `safety.steer_angle_max_deg` (45°). Keep the safety limit below it so that the FAULT comes before the stop.)doc",
        {.scale = kRadPerDeg}),
    number<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::end_stop_stiffness_Nm_per_rad>(
        "end_stop_stiffness_Nm_per_rad", "N·m/rad", 0, 1e5, R"doc(End-stop spring (project choice).)doc"),
    number<&Config::virtual_rig, &VR::steering, &SteeringAssemblyConfig::end_stop_damping_Nms_per_rad>(
        "end_stop_damping_Nms_per_rad", "N·m·s/rad", 0, 1e3, R"doc(End-stop damper (project choice).)doc"),
};

const Key kDriveKeys[] = {
    number<&Config::virtual_rig, &VR::drive, &DriveConfig::command_lowpass_hz>(
        "command_lowpass_hz", "Hz", 0, 1e4,
        R"doc(First-order low-pass on the velocity command. `0` turns it off. The default is the original rig's analogue command low-pass (rig-facts.md).)doc"),
    number<&Config::virtual_rig, &VR::drive, &DriveConfig::proportional_gain_Nm_per_radps>(
        "proportional_gain_Nm_per_radps", "N·m/(rad/s)", 0, 1e4,
        R"doc(P gain of the velocity loop. The rig's "0.415 (drive units)" cannot be converted, because the drive's scaling is not published. 80 gives a loop bandwidth Kp/I_total ≈ 966 rad/s, a ≈1 ms time constant (derivation in `virtual_rig_config.hpp`). Lower it to mimic a soft drive and feel how admittance control degrades.)doc"),
    number<&Config::virtual_rig, &VR::drive, &DriveConfig::integral_gain_Nm_per_rad>(
        "integral_gain_Nm_per_rad", "N·m/rad", 0, 1e6,
        R"doc(I gain. The default keeps the rig's integral time Kp/Ki = 0.415/6.243 s = 66.5 ms (rig-facts.md gains 0.415 and 6.243). If you change Kp, scale this by the same factor.)doc",
        {.default_note = R"((80 × 6.243/0.415))"}),
    number<&Config::virtual_rig, &VR::drive, &DriveConfig::torque_limit_Nm>(
        "torque_limit_Nm", "N·m", 0.01, 100,
        R"doc(Motor torque limit: the full scale of the rig's motor (rig-facts.md).)doc"),
    number<&Config::virtual_rig, &VR::drive, &DriveConfig::max_velocity_radps>(
        "max_velocity_radps", "rad/s", 0.01, 1000,
        R"doc(The drive's own clamp of the velocity command (its maximum speed, 1146 °/s). It sits behind the daemon's `safety.steer_rate_max_degps`.)doc"),
    number<&Config::virtual_rig, &VR::drive, &DriveConfig::quick_stop_rate_threshold_radps>(
        "quick_stop_rate_threshold_radps", "rad/s", 1e-6, 10,
        R"doc(Quick stop commands velocity 0 with the full torque limit until abs(rate) < this threshold…)doc"),
    number<&Config::virtual_rig, &VR::drive, &DriveConfig::quick_stop_hold_s>(
        "quick_stop_hold_s", "s", 0, 10,
        R"doc(…for this long (so the sensor spring's twist oscillation decays). Then the drive disables, leaving the shaft at rest.)doc"),
    number<&Config::virtual_rig, &VR::drive, &DriveConfig::quick_stop_timeout_s>(
        "quick_stop_timeout_s", "s", 0.001, 10,
        R"doc(The drive disables after this long in quick stop at the latest, even if the shaft never settled.)doc"),
};

const Key kTorqueSensorKeys[] = {
    number<&Config::virtual_rig, &VR::torque_sensor, &TorqueSensorConfig::full_scale_Nm>(
        "full_scale_Nm", "N·m", 0.01, 1000,
        R"doc(Torque at half the ADC range. rig-facts.md: "MAX ≈ 43 N·m per half range".)doc"),
    integer<&Config::virtual_rig, &VR::torque_sensor, &TorqueSensorConfig::adc_bits>(
        "adc_bits", "bits", 8, 24,
        R"doc(ADC resolution (rig-facts.md: 12-bit). If you change it, also set `adc_zero_counts` within the new range.)doc"),
    integer<&Config::virtual_rig, &VR::torque_sensor, &TorqueSensorConfig::adc_zero_counts>(
        "adc_zero_counts", "counts", 0, (1 << 24) - 1,
        R"doc(ADC reading at zero torque (rig-facts.md: 2042–2047).)doc",
        {.allowed = "at most 2^`adc_bits` − 1"}),
    number<&Config::virtual_rig, &VR::torque_sensor, &TorqueSensorConfig::adc_rate_hz>(
        "adc_rate_hz", "Hz", 100.0, 1e6,
        R"doc(ADC sampling rate (rig-facts.md: 10 kHz). The ADC samples on the sub-step grid, so the effective rate is `sub_step_rate_hz / round(sub_step_rate_hz / adc_rate_hz)`.)doc",
        {.allowed = "at most `sub_step_rate_hz`"}),
    integer<&Config::virtual_rig, &VR::torque_sensor, &TorqueSensorConfig::average_samples>(
        "average_samples", "samples", 1, 16,
        R"doc(Moving-average length of the reading (rig-facts.md: 5 samples).)doc"),
    number<&Config::virtual_rig, &VR::torque_sensor, &TorqueSensorConfig::torque_noise_std_Nm>(
        "torque_noise_std_Nm", "N·m", 0, 10,
        R"doc(Gaussian noise added to each ADC sample before quantisation, seeded by `seed`. The default is a project choice, not a rig measurement. Set `0` for noise-free comparisons.)doc"),
    number<&Config::virtual_rig, &VR::torque_sensor, &TorqueSensorConfig::torque_offset_Nm>(
        "torque_offset_Nm", "N·m", -43, 43,
        R"doc(A constant offset of the reading, for example a zero that drifted. Use it to test how the virtual torque and the rider react to a biased sensor. On the virtual rig `bikesimctl calibrate torque-zero` corrects this key (there is no separate reader calibration).)doc"),
    integer<&Config::virtual_rig, &VR::torque_sensor, &TorqueSensorConfig::sign>(
        "sign", "", -1, 1,
        R"doc(`1`: the reading is eq. 2's T_S. `-1`: an inverted sensor (reading = −T_S + offset + noise), as the original rig's wiring reads (rig-facts.md "Sign"). `bikesimctl calibrate torque-sign` detects it and prints the corrected value.)doc",
        {.allowed = "not 0"}),
};

const Key kSteerEncoderKeys[] = {
    integer<&Config::virtual_rig, &VR::steer_encoder, &SteerEncoderConfig::counts_per_rev>(
        "counts_per_rev", "counts/rev", 16, 1'000'000'000,
        R"doc(Resolution of the steer-angle encoder (rig-facts.md). It must be a TOML integer.)doc"),
    choice<&Config::virtual_rig, &VR::steer_encoder, &SteerEncoderConfig::location>(
        "location", kEncoderLocationNames,
        R"doc(Which inertia the encoder measures. With `"spring"` coupling the two differ by the sensor's twist.)doc"),
};

const Key kRearWheelKeys[] = {
    integer<&Config::virtual_rig, &VR::rear_wheel, &RearWheelEncoderConfig::counts_per_rev>(
        "counts_per_rev", "counts/rev", 1, 1'000'000'000,
        R"doc(Counts per rear-wheel revolution: 48 lines × 4 edges × 6 roller ratio (rig-facts.md).)doc"),
    number<&Config::virtual_rig, &VR::rear_wheel, &RearWheelEncoderConfig::wheel_radius_m>(
        "wheel_radius_m", "m", 0.01, 2,
        R"doc(v = r × wheel rate. The default is the benchmark bicycle's rR (Meijaard 2007 Table 1).)doc"),
    choice<&Config::virtual_rig, &VR::rear_wheel, &RearWheelEncoderConfig::estimator>(
        "estimator", kEstimatorNames,
        R"doc(`"foaw"`: end-fit first-order adaptive window (Janabi-Sharifi, Hayward & Chen 2000), as on the original rig (rig-facts.md). `"difference"`: the count difference over one cycle, which is very coarse at 1152 counts/rev and is useful only for comparison.)doc"),
    integer<&Config::virtual_rig, &VR::rear_wheel, &RearWheelEncoderConfig::foaw_window_samples>(
        "foaw_window_samples", "samples", 2, kMaxFoawWindow,
        R"doc(Longest FOAW window (rig-facts.md: 32 at 1 ms).)doc"),
    number<&Config::virtual_rig, &VR::rear_wheel, &RearWheelEncoderConfig::foaw_error_counts>(
        "foaw_error_counts", "counts", 0.001, 1000, R"doc(FOAW error bound (rig-facts.md: 3).)doc"),
    choice<&Config::virtual_rig, &VR::rear_wheel, &RearWheelEncoderConfig::foaw_best_fit>(
        "foaw_fit", kFoawFitNames,
        R"doc(`"end"`: the slope of the line through the newest and the oldest sample of the window. `"best"`: the least-squares slope over the window, which must lie within ±`foaw_error_counts` of every sample (Janabi-Sharifi, Hayward, Chen 2000; the firmware's variant, rig-facts.md).)doc"),
    integer<&Config::virtual_rig, &VR::rear_wheel, &RearWheelEncoderConfig::average_samples>(
        "average_samples", "samples", 1, 16,
        R"doc(A moving average over the last n speed estimates after the FOAW. `1` = none; the firmware used 5.)doc"),
};

const Key kSpeedProfileKeys[] = {
    choice<&Config::virtual_rig, &VR::speed_profile, &SpeedProfileConfig::kind>(
        "kind", kSpeedProfileNames, R"doc(The shape of the profile.)doc"),
    number<&Config::virtual_rig, &VR::speed_profile, &SpeedProfileConfig::constant_mps>(
        "constant_mps", "m/s", -20, 20, R"doc(`kind = "constant"`: the speed.)doc"),
    number<&Config::virtual_rig, &VR::speed_profile, &SpeedProfileConfig::ramp_v0_mps>(
        "ramp_v0_mps", "m/s", -20, 20, R"doc(`kind = "ramp"`: the speed before `ramp_start_s`…)doc"),
    number<&Config::virtual_rig, &VR::speed_profile, &SpeedProfileConfig::ramp_v1_mps>(
        "ramp_v1_mps", "m/s", -20, 20, R"doc(…the speed after the ramp…)doc"),
    number<&Config::virtual_rig, &VR::speed_profile, &SpeedProfileConfig::ramp_start_s>(
        "ramp_start_s", "s", 0, 1e6, R"doc(…the time the ramp starts (virtual time since start)…)doc"),
    number<&Config::virtual_rig, &VR::speed_profile, &SpeedProfileConfig::ramp_duration_s>(
        "ramp_duration_s", "s", 0, 1e6,
        R"doc(…and how long the linear change from v0 to v1 takes. Use a ramp to sweep through the weave speed (4.29 m/s) in one run.)doc"),
    custom_numbers(
        "table_t_s", "s", 0.0, 1e6, 0,
        R"doc(`kind = "table"`: the breakpoint times. The speed is interpolated linearly and held constant outside the table. If `table_t_s` or `table_v_mps` is present, both are read and checked even for another `kind`.)doc",
        {.allowed = "1..64 elements, strictly increasing; **required** when `kind = \"table\"`",
         .shown_default = "none"},
        &read_speed_table),
    custom_numbers("table_v_mps", "m/s", -20.0, 20.0, 0, R"doc(The speeds at those times.)doc",
                   {.allowed = "as many elements as `table_t_s`", .shown_default = "none"}, &read_nothing),
};

const Key kRiderKeys[] = {
    choice<&Config::virtual_rig, &VR::rider, &RiderConfig::kind>(
        "kind", kRiderNames,
        R"doc(`"hands-off"`: no torque, as in the paper's Fig. 3 (T_δ = 0). `"torque-script"`: replay a torque from a CSV file. `"balance"`: a delayed PD balance controller on the virtual roll.)doc"),
    custom(
        string<&Config::virtual_rig, &VR::rider, &RiderConfig::torque_script_path>(
            "torque_script_path",
            R"doc(A CSV with a header row, a time column `t_s` and a torque column. The torque is interpolated linearly and is 0 before the first row and after the last. For example, `tests/reference/fig3a-rig-log.csv` replays the rider torque of the paper's Fig. 3a run. The file is opened at rig creation, not by `--check-config` (a missing file exits 1).)doc",
            {.allowed =
                 R"(a CSV file; **required** for `"torque-script"`; relative to the config file's folder)"}),
        &read_torque_script_path),
    string<&Config::virtual_rig, &VR::rider, &RiderConfig::torque_script_column>(
        "torque_script_column",
        R"doc(The torque column. If empty, `T_Nm` is used when present, else `T_delta_Nm` (the fig3a log's column).)doc",
        {.allowed = R"(a column name of that CSV)"}),
    number<&Config::virtual_rig, &VR::rider, &RiderConfig::torque_script_scale>(
        "torque_script_scale", "", -100, 100,
        R"doc(Multiplies the column. Use it to change the units or the sign, or to scale an experiment.)doc"),
    number<&Config::virtual_rig, &VR::rider, &RiderConfig::balance_delay_s>(
        "balance_delay_s", "s", 0, 1.0,
        R"doc(`"balance"`: the rider reacts to φ and φ̇ as they were this long ago (a fixed ring buffer of at most 1024 ms). The defaults below keep abs(φ) < 6° for 60 s from φ0 = 5° with delays 0–0.05 s. They fail from about 0.07 s (`tests/sim/test_closed_loop.cpp`). Raise it to study reaction time.)doc"),
    number<&Config::virtual_rig, &VR::rider, &RiderConfig::balance_roll_gain_Nm_per_rad>(
        "balance_roll_gain_Nm_per_rad", "N·m/rad", -1e3, 1e3,
        R"doc(T = roll_gain·φ_d + roll_rate_gain·φ̇_d − steer_rate_damping·δ̇_handlebar. Tuned against the closed loop through the virtual rig at 3 m/s with the benchmark bicycle (grid search, see `virtual_rig_config.hpp`).)doc"),
    number<&Config::virtual_rig, &VR::rider, &RiderConfig::balance_roll_rate_gain_Nm_per_radps>(
        "balance_roll_rate_gain_Nm_per_radps", "N·m/(rad/s)", -1e3, 1e3,
        R"doc(Roll-rate gain (see above).)doc"),
    number<&Config::virtual_rig, &VR::rider, &RiderConfig::balance_steer_rate_damping_Nm_per_radps>(
        "balance_steer_rate_damping_Nm_per_radps", "N·m/(rad/s)", -1e3, 1e3,
        R"doc(Arm damping on the handlebar's own rate, with no delay.)doc"),
    number<&Config::virtual_rig, &VR::rider, &RiderConfig::balance_torque_limit_Nm>(
        "balance_torque_limit_Nm", "N·m", 0.01, 100, R"doc(The rider's torque saturates here.)doc"),
};

// The tables of this file with their paths, in the order the loader reads them.
const Section kVirtualRigSections[] = {
    {"rig.virtual", kVirtualRigKeys},
    {"rig.virtual.steering", kSteeringKeys},
    {"rig.virtual.drive", kDriveKeys},
    {"rig.virtual.torque_sensor", kTorqueSensorKeys},
    {"rig.virtual.steer_encoder", kSteerEncoderKeys},
    {"rig.virtual.rear_wheel", kRearWheelKeys},
    {"rig.virtual.speed_profile", kSpeedProfileKeys},
    {"rig.virtual.rider", kRiderKeys},
};
}  // namespace

std::span<const Section> virtual_rig_sections() { return kVirtualRigSections; }
}  // namespace bikesim::config::schema_detail
