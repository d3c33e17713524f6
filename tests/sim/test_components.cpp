// Components of hal/sim: encoders (the FOAW itself: tests/core), torque sensor ADC, drive velocity loop,
// steering assembly, rollers, config checks.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bikesim/config/rig_checks.hpp"
#include "bikesim/sim/config_names.hpp"
#include "bikesim/sim/drive_velocity_loop.hpp"
#include "bikesim/sim/encoders.hpp"
#include "bikesim/sim/gaussian_noise.hpp"
#include "bikesim/sim/physical_rig.hpp"
#include "bikesim/sim/rollers.hpp"
#include "bikesim/sim/steering_assembly.hpp"
#include "bikesim/sim/torque_sensor.hpp"

using namespace bikesim::sim;

TEST_CASE("steer encoder: 152000 counts/rev, floor quantization, exact multiples of the resolution") {
  SteerEncoder enc(152000);
  const double res = 2.0 * kPi / 152000.0;
  CHECK(enc.resolution_rad() == res);
  for (long k : {-152000L, -76001L, -3L, -1L, 0L, 1L, 2L, 38000L, 151999L}) {
    const double mid = (static_cast<double>(k) + 0.5) * res;  // inside count k
    CHECK(enc.counts(mid) == k);
    CHECK(enc.quantize(mid) == static_cast<double>(k) * res);
  }
  GaussianNoise rng(7);
  for (int i = 0; i < 2000; ++i) {
    const double angle = (rng.uniform() - 0.5) * 2.0;  // +-1 rad
    const double q = enc.quantize(angle);
    CHECK(angle - q >= 0.0);
    CHECK(angle - q < res * (1.0 + 1e-9));
    const double counts = q / res;
    CHECK(std::abs(counts - std::nearbyint(counts)) < 1e-6);
  }
}

TEST_CASE("rear-wheel encoder: 1152 counts/rev quantization of the wheel angle") {
  RearWheelEncoderConfig cfg;
  RearWheelEncoder enc(cfg);
  const double res = 2.0 * kPi / 1152.0;
  CHECK(enc.resolution_rad() == res);
  enc.sample(10.5 * res, 0.0);
  CHECK(enc.counts() == 10);
  CHECK(enc.angle_rad() == 10.0 * res);
  enc.sample(2.0 * kPi + 0.25 * res, 0.001);  // one revolution + a quarter count
  CHECK(enc.counts() == 1152);
  enc.sample(-0.5 * res, 0.001);
  CHECK(enc.counts() == -1);
}

namespace {
// Rear-wheel encoder at constant speed v (optionally accelerating) sampled every 1 ms; returns the max
// |error| of the estimate after the first `skip` samples.
double max_speed_error(RearWheelEncoderConfig cfg, double v0, double accel, double phase_rad, int samples,
                       int skip) {
  RearWheelEncoder enc(cfg);
  const double T = 0.001;
  double max_err = 0.0;
  enc.sample(phase_rad, 0.0);
  for (int k = 1; k <= samples; ++k) {
    const double t = k * T;
    const double wheel = phase_rad + (v0 * t + 0.5 * accel * t * t) / cfg.wheel_radius_m;
    enc.sample(wheel, T);
    if (k >= skip) max_err = std::max(max_err, std::abs(enc.speed_mps() - (v0 + accel * t)));
  }
  return max_err;
}
}  // namespace

TEST_CASE("FOAW on a constant-speed ramp: error below one count over the full window") {
  RearWheelEncoderConfig cfg;  // 1152 counts, rR = 0.3, window 32, 3 counts
  // Bound (derivation in encoders.hpp): with floor quantization every sample lies within 1 count of the line
  // through two quantized samples, so the full window (31 intervals) is kept and |slope error| < 1 count /
  // (31 T).
  const double count_m = cfg.wheel_radius_m * 2.0 * kPi / 1152.0;  // 1.636 mm of tread per count
  const double bound = count_m / (31.0 * 0.001);                   // 0.0528 m/s
  for (double v : {0.7, 1.0, 3.0, 5.0, 7.3}) {
    for (double phase : {0.0, 0.3e-3, 2.9e-3}) {
      CAPTURE(v);
      CAPTURE(phase);
      CHECK(max_speed_error(cfg, v, 0.0, phase, 2000, 32) < bound);
    }
  }
  SUBCASE("uses the full window at constant speed") {
    RearWheelEncoder enc(cfg);
    for (int k = 0; k < 100; ++k) enc.sample(5.0 * k * 0.001 / 0.3, 0.001);
    CHECK(enc.foaw().last_window() == 31);
  }
  SUBCASE("the one-cycle difference estimator does not meet that bound (the test discriminates)") {
    auto diff = cfg;
    diff.estimator = RearWheelEncoderConfig::Estimator::kDifference;
    CHECK(max_speed_error(diff, 5.0, 0.0, 0.0, 2000, 32) > 10.0 * bound);
  }
  SUBCASE("accelerating 2.5 m/s^2: quantization bound plus the half-window lag a (N-1) T / 2") {
    // Curvature over the window a (31 T)^2 / 8 = 0.18 counts < 3 counts: the window does not shrink.
    CHECK(max_speed_error(cfg, 0.5, 2.5, 0.0, 1800, 32) < bound + 2.5 * 31.0 * 0.001 / 2.0);
  }
}

TEST_CASE("torque sensor ADC: T = (adc - zero) * 43/2048, saturation at the rails, seeded noise") {
  TorqueSensorConfig cfg;
  cfg.torque_noise_std_Nm = 0.0;
  TorqueSensor s(cfg, 1);
  const double lsb = 43.0 / 2048.0;
  CHECK(s.lsb_Nm() == lsb);
  for (double T : {0.0, 0.01, 1.234, -5.5, 20.0}) {
    for (int i = 0; i < 5; ++i) s.sample(T);
    CHECK(s.reading_Nm() == doctest::Approx(std::nearbyint(T / lsb) * lsb).epsilon(1e-12));
    CHECK(std::abs(s.reading_Nm() - T) <= lsb / 2 + 1e-12);
    CHECK_FALSE(s.saturated());
  }
  for (int i = 0; i < 5; ++i) s.sample(100.0);
  CHECK(s.last_counts() == 4095);
  CHECK(s.reading_Nm() == doctest::Approx((4095 - 2047) * lsb));
  CHECK(s.reading_Nm() <= 43.0);
  CHECK(s.saturated());
  for (int i = 0; i < 5; ++i) s.sample(-100.0);
  CHECK(s.last_counts() == 0);
  CHECK(s.reading_Nm() >= -43.0);
  CHECK(s.saturated());
  SUBCASE("5-sample moving average") {
    TorqueSensor a(cfg, 1);
    for (int i = 0; i < 5; ++i) a.sample(0.0);
    a.sample(10.0 * lsb);  // one sample of 10 counts
    CHECK(a.reading_Nm() == doctest::Approx(2.0 * lsb));
  }
  SUBCASE("offset and noise") {
    auto noisy = cfg;
    noisy.torque_noise_std_Nm = 0.5;
    noisy.torque_offset_Nm = 1.0;
    noisy.average_samples = 1;
    TorqueSensor a(noisy, 42), b(noisy, 42), c(noisy, 43);
    double sum = 0.0, sum2 = 0.0;
    bool differs = false;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      a.sample(2.0);
      b.sample(2.0);
      c.sample(2.0);
      CHECK(a.reading_Nm() == b.reading_Nm());
      differs = differs || a.reading_Nm() != c.reading_Nm();
      sum += a.reading_Nm();
      sum2 += a.reading_Nm() * a.reading_Nm();
    }
    CHECK(differs);
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    CHECK(mean == doctest::Approx(3.0).epsilon(0.01));  // 4-sigma of the mean: 0.014 Nm
    CHECK(sd == doctest::Approx(0.5).epsilon(0.03));
  }
}

namespace {
VirtualRigConfig quiet_config() {
  VirtualRigConfig cfg;
  cfg.torque_sensor.torque_noise_std_Nm = 0.0;
  return cfg;
}
}  // namespace

TEST_CASE("drive: step in the rate command is tracked within a few ms, small overshoot") {
  PhysicalRig rig(quiet_config());
  rig.drive().enable(0.0);
  const double step = 0.1;  // rad/s: 4 N m at the P gain, below the torque limit
  rig.drive().set_command(step);
  double t90 = -1.0, overshoot = 0.0;
  double max_torque = 0.0;
  const std::uint64_t sub_ns = 50'000;  // observe at 20 kHz
  for (int i = 1; i <= 2000; ++i) {
    rig.advance(sub_ns, 0.0);
    const double rate = rig.truth().steering.motor_rate_radps;
    if (t90 < 0 && rate >= 0.9 * step) t90 = i * 50e-6;
    overshoot = std::max(overshoot, rate - step);
    max_torque = std::max(max_torque, std::abs(rig.sensors().drive_torque_Nm));
  }
  MESSAGE("90% rise time " << t90 * 1e3 << " ms, overshoot " << overshoot / step * 100 << " %");
  // Stated requirement: 90 % within 8 ms (time constants: command filter 1.6 ms, velocity loop 1.0 ms; the
  // cascade of the two reaches 90 % at 5.1 ms, the integrator and the sensor spring add a little), overshoot
  // below 10 %, within 1 % after 100 ms (the PI's slow tail has the integral time 66.5 ms).
  CHECK(t90 > 0.0);
  CHECK(t90 < 0.008);
  CHECK(overshoot < 0.10 * step);
  CHECK(std::abs(rig.truth().steering.motor_rate_radps - step) < 0.01 * step);
  CHECK(std::abs(rig.truth().steering.upper_rate_radps - step) < 0.01 * step);
  CHECK(max_torque <= 10.78);
}

TEST_CASE("drive: torque limit respected on a large step, anti-windup limits the overshoot") {
  PhysicalRig rig(quiet_config());
  rig.drive().enable(0.0);
  rig.drive().set_command(3.0);
  const double I_total = 0.0828;
  double max_torque = 0.0, max_rate = 0.0;
  for (int k = 1; k <= 150; ++k) {  // 0.3 rad travel: far from the end-stop
    rig.advance(1'000'000, 0.0);
    max_torque = std::max(max_torque, std::abs(rig.sensors().drive_torque_Nm));
    max_rate = std::max(max_rate, rig.truth().steering.motor_rate_radps);
    if (k == 10) {
      // Saturated acceleration 10.78 / 0.0828 = 130 rad/s^2 (the filter's first ms asks less: allow 10 %).
      CHECK(rig.truth().steering.motor_rate_radps == doctest::Approx(10.78 / I_total * 0.010).epsilon(0.10));
      CHECK(rig.drive().saturated());
    }
  }
  CHECK(max_torque <= 10.78 + 1e-12);
  CHECK(max_rate < 3.0 * 1.05);
  CHECK(rig.truth().steering.motor_rate_radps == doctest::Approx(3.0).epsilon(0.01));
}

TEST_CASE("drive: quick stop brakes to zero with the torque limit and disables, disabled = free shaft") {
  PhysicalRig rig(quiet_config());
  rig.drive().enable(0.0);
  rig.drive().set_command(2.0);
  for (int k = 0; k < 200; ++k) rig.advance(1'000'000, 0.0);
  REQUIRE(rig.truth().steering.motor_rate_radps == doctest::Approx(2.0).epsilon(0.01));
  rig.drive().quick_stop();
  rig.drive().set_command(3.0);  // ignored while stopping
  int cycles = 0;
  while (rig.drive().mode() != DriveVelocityLoop::Mode::kDisabled && cycles < 1000) {
    rig.advance(1'000'000, 0.0);
    CHECK(std::abs(rig.sensors().drive_torque_Nm) <= 10.78);
    ++cycles;
  }
  // 2 rad/s at 130 rad/s^2 = 15 ms, then held still for quick_stop_hold_s = 50 ms.
  CHECK(cycles >= 50);
  CHECK(cycles < 100);
  CHECK(std::abs(rig.truth().steering.motor_rate_radps) < 0.01 + 1e-3);
  // Disabled: no motor torque; a rider torque accelerates the whole assembly freely.
  const auto momentum = [&] {
    const auto& st = rig.truth().steering;
    return 0.0413 * st.upper_rate_radps + (0.0828 - 0.0413) * st.motor_rate_radps;
  };
  const double before = momentum();
  rig.advance(10'000'000, 0.5);
  CHECK(rig.sensors().drive_torque_Nm == 0.0);
  CHECK(momentum() - before ==
        doctest::Approx(0.5 * 0.010).epsilon(1e-9));  // the rider's impulse, nothing else
}

TEST_CASE("steering assembly: sign convention I_u delta_u'' = T_rider + T_S, rigid and spring") {
  for (auto coupling :
       {SteeringAssemblyConfig::Coupling::kSpring, SteeringAssemblyConfig::Coupling::kRigid}) {
    SteeringAssemblyConfig cfg;
    cfg.coupling = coupling;
    SteeringAssembly s(cfg);
    // Hold the motor side with a torque opposite to the rider's: quasi-static T_S = -T_rider.
    const double h = 50e-6;
    const bool rigid = coupling == SteeringAssemblyConfig::Coupling::kRigid;
    for (int i = 0; i < 40000; ++i) {
      const double motor = -1.5 - 200.0 * s.state().motor_rate_radps - 2000.0 * s.state().motor_angle_rad;
      // Spring: the step uses the transmitted torque of the state it starts from; rigid: the step's internal
      // torque.
      const double used_before = s.state().sensor_torque_Nm;
      s.step(1.5, motor, h);
      const auto& st = s.state();
      const double T_S = rigid ? st.sensor_torque_Nm : used_before;
      REQUIRE(cfg.upper_inertia_kgm2 * st.upper_accel_radps2 == doctest::Approx(1.5 + T_S).epsilon(1e-9));
    }
    if (coupling == SteeringAssemblyConfig::Coupling::kSpring) {
      CHECK(s.state().sensor_torque_Nm == doctest::Approx(-1.5).epsilon(1e-3));
      // The twist of the sensor: 1.5 / 3000 rad.
      CHECK(s.state().upper_angle_rad - s.state().motor_angle_rad ==
            doctest::Approx(1.5 / 3000.0).epsilon(1e-3));
    }
  }
}

TEST_CASE("steering assembly: end-stop pushes back beyond the limit") {
  SteeringAssemblyConfig cfg;
  SteeringAssembly s(cfg);
  s.reset(0.0, 5.0);  // free shaft heading for the 60 deg stop
  double max_angle = 0.0;
  int i = 0;
  while (!s.beyond_end_stop() && i++ < 20000) s.step(0.0, 0.0, 50e-6);
  REQUIRE(s.beyond_end_stop());
  while (s.beyond_end_stop() && i++ < 40000) {
    s.step(0.0, 0.0, 50e-6);
    max_angle = std::max(max_angle, s.state().motor_angle_rad);
    CHECK(s.state().end_stop_torque_Nm <= 0.0);  // pushes back, never pulls
  }
  CHECK_FALSE(s.beyond_end_stop());
  CHECK(max_angle < cfg.end_stop_angle_rad + 0.2);
  CHECK(s.state().motor_rate_radps < 0.0);  // bounced back
}

TEST_CASE("rollers: constant, ramp, table with linear interpolation") {
  SpeedProfileConfig c;
  c.constant_mps = 4.0;
  CHECK(Rollers(c).speed_mps(12.0) == 4.0);
  c.kind = SpeedProfileConfig::Kind::kRamp;
  c.ramp_v0_mps = 1.0;
  c.ramp_v1_mps = 5.0;
  c.ramp_start_s = 2.0;
  c.ramp_duration_s = 4.0;
  Rollers ramp(c);
  CHECK(ramp.speed_mps(0.0) == 1.0);
  CHECK(ramp.speed_mps(3.0) == doctest::Approx(2.0));
  CHECK(ramp.speed_mps(10.0) == 5.0);
  c.kind = SpeedProfileConfig::Kind::kTable;
  c.table[0] = {0.0, 0.0};
  c.table[1] = {1.0, 2.0};
  c.table[2] = {3.0, 2.0};
  c.table[3] = {4.0, 6.0};
  c.table_size = 4;
  Rollers table(c);
  CHECK(table.speed_mps(-1.0) == 0.0);
  CHECK(table.speed_mps(0.5) == doctest::Approx(1.0));
  CHECK(table.speed_mps(2.0) == doctest::Approx(2.0));
  CHECK(table.speed_mps(3.75) == doctest::Approx(5.0));
  CHECK(table.speed_mps(9.0) == 6.0);
}

TEST_CASE("rollers + rear-wheel encoder in the rig: measured speed follows a ramp") {
  VirtualRigConfig cfg = quiet_config();
  cfg.speed_profile.kind = SpeedProfileConfig::Kind::kRamp;
  cfg.speed_profile.ramp_v0_mps = 2.0;
  cfg.speed_profile.ramp_v1_mps = 5.0;
  cfg.speed_profile.ramp_start_s = 0.5;
  cfg.speed_profile.ramp_duration_s = 1.0;
  PhysicalRig rig(cfg);
  const double bound = 0.0528 + 3.0 * 0.031 / 2.0;  // quantization + half-window lag at 3 m/s^2
  for (int k = 1; k <= 3000; ++k) {
    rig.advance(1'000'000, 0.0);
    if (k > 40) {
      CAPTURE(k);
      CHECK(std::abs(rig.sensors().speed_mps - rig.truth().roller_speed_mps) < bound);
    }
  }
  CHECK(rig.truth().rear_wheel_angle_rad ==
        doctest::Approx((2.0 * 0.5 + 3.5 * 1.0 + 5.0 * 1.5) / 0.3).epsilon(1e-9));
}

// The message of check_virtual_rig (a ConfigError), nothing when the config is valid.
std::optional<std::string> problem_of(const VirtualRigConfig& cfg) {
  namespace config = bikesim::config;
  try {
    config::check_virtual_rig(cfg);
  } catch (const config::ConfigError& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

// A key's own range is the schema's, checked by the loader (tests/config: "the rig keys' ranges are the
// schema's"); check_virtual_rig has what a range cannot say.
TEST_CASE("the virtual rig's checks name the field and what is allowed: relations and buffer limits") {
  VirtualRigConfig cfg;
  CHECK_FALSE(problem_of(cfg).has_value());
  cfg.steering.sensor_stiffness_Nm_per_rad = 1e6;  // too stiff for 10 kHz: omega*h = 0.69
  cfg.sub_step_rate_hz = 10000.0;
  REQUIRE(problem_of(cfg).has_value());
  CHECK(problem_of(cfg)->find("too stiff") != std::string::npos);
  cfg.steering.coupling = SteeringAssemblyConfig::Coupling::kRigid;  // no spring, no sub-step limit
  CHECK_FALSE(problem_of(cfg).has_value());
  cfg = VirtualRigConfig{};
  cfg.torque_sensor.adc_zero_counts = 4096;  // beyond 12 bits
  REQUIRE(problem_of(cfg).has_value());
  CHECK(problem_of(cfg)->find("torque_sensor.adc_zero_counts = 4096: allowed [0, 4095]") !=
        std::string::npos);
  cfg = VirtualRigConfig{};
  cfg.torque_sensor.adc_rate_hz = 2.0 * cfg.sub_step_rate_hz;
  REQUIRE(problem_of(cfg).has_value());
  CHECK(problem_of(cfg)->find("allowed at most sub_step_rate_hz") != std::string::npos);
  cfg = VirtualRigConfig{};
  cfg.torque_sensor.sign = 0;
  REQUIRE(problem_of(cfg).has_value());
  CHECK(problem_of(cfg)->find("torque_sensor.sign = 0: allowed -1, 1") != std::string::npos);
  cfg = VirtualRigConfig{};
  cfg.rear_wheel.foaw_window_samples = static_cast<int>(kMaxFoawWindow) + 1;
  REQUIRE(problem_of(cfg).has_value());
  CHECK(problem_of(cfg)->find("rear_wheel.foaw_window_samples") != std::string::npos);
  cfg = VirtualRigConfig{};
  cfg.rider.balance_delay_s = 1.1;  // beyond the 1024-sample buffer at 1 ms
  REQUIRE(problem_of(cfg).has_value());
  CHECK(problem_of(cfg)->find("rider.balance_delay_s = 1.1: allowed [0, 1.023]") != std::string::npos);
  cfg = VirtualRigConfig{};
  cfg.speed_profile.kind = SpeedProfileConfig::Kind::kTable;
  cfg.speed_profile.table_size = 2;
  cfg.speed_profile.table[0] = {1.0, 1.0};
  cfg.speed_profile.table[1] = {1.0, 2.0};
  REQUIRE(problem_of(cfg).has_value());
  CHECK(problem_of(cfg)->find("speed_profile.table[1].t_s") != std::string::npos);
  cfg = VirtualRigConfig{};
  cfg.rider.kind = RiderConfig::Kind::kTorqueScript;
  REQUIRE(problem_of(cfg).has_value());
  CHECK(problem_of(cfg)->find("rider.torque_script_path") != std::string::npos);
}

TEST_CASE("config names: every enum spelling round-trips, unknown spellings are refused") {
  for (auto v : {SteeringAssemblyConfig::Coupling::kSpring, SteeringAssemblyConfig::Coupling::kRigid}) {
    CHECK(coupling_from_name(name_of(v)) == v);
  }
  for (auto v : {SteerEncoderConfig::Location::kMotorSide, SteerEncoderConfig::Location::kUpperAssembly}) {
    CHECK(encoder_location_from_name(name_of(v)) == v);
  }
  for (auto v : {RearWheelEncoderConfig::Estimator::kFoaw, RearWheelEncoderConfig::Estimator::kDifference}) {
    CHECK(estimator_from_name(name_of(v)) == v);
  }
  for (auto v : {SpeedProfileConfig::Kind::kConstant, SpeedProfileConfig::Kind::kRamp,
                 SpeedProfileConfig::Kind::kTable}) {
    CHECK(speed_profile_from_name(name_of(v)) == v);
  }
  for (auto v :
       {RiderConfig::Kind::kHandsOff, RiderConfig::Kind::kTorqueScript, RiderConfig::Kind::kBalance}) {
    CHECK(rider_from_name(name_of(v)) == v);
  }
  CHECK(name_of(RiderConfig::Kind::kTorqueScript) == "torque-script");
  CHECK_FALSE(rider_from_name("handsoff").has_value());
  CHECK_FALSE(coupling_from_name("Spring").has_value());
  CHECK_FALSE(speed_profile_from_name("").has_value());
}
