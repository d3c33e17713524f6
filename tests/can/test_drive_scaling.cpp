// DriveScaling and SteerTorqueScaling (hal/can/include/bikesim/can/drive_scaling.hpp): the unit conversions
// that the master (CanRig) and the drive emulator share. Round trips to within half a unit, saturation at the
// objects' widths, non-finite input, and the defaults of rig-facts.md.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "bikesim/can/can_rig_config.hpp"
#include "bikesim/can/drive_scaling.hpp"
#include "bikesim/core/units.hpp"

using bikesim::can::CanRigConfig;
using bikesim::can::DriveScaling;
using bikesim::can::SteerTorqueScaling;
using bikesim::core::kPi;

namespace {
DriveScaling odd_scaling() {  // factors that are not 1 and an angle offset, so a swapped factor shows
  CanRigConfig c;
  c.steer_encoder_counts_per_rev = 40000.0;
  c.velocity_units_per_count_per_s = 0.1;
  c.rated_torque_Nm = 3.5;
  c.torque_actual_units_per_rated = 1000.0;
  c.steer_angle_zero_counts = -1234;
  return DriveScaling::from(c);
}
}  // namespace

TEST_CASE("DriveScaling::from takes the [rig.can] scale factors") {
  CanRigConfig c;
  c.steer_encoder_counts_per_rev = 1.0;
  c.velocity_units_per_count_per_s = 2.0;
  c.rated_torque_Nm = 3.0;
  c.torque_actual_units_per_rated = 4.0;
  c.steer_angle_zero_counts = 5;
  const DriveScaling s = DriveScaling::from(c);
  CHECK(s.steer_encoder_counts_per_rev == 1.0);
  CHECK(s.velocity_units_per_count_per_s == 2.0);
  CHECK(s.rated_torque_Nm == 3.0);
  CHECK(s.torque_actual_units_per_rated == 4.0);
  CHECK(s.steer_angle_zero_counts == 5);
}

TEST_CASE("velocity: units -> rad/s -> units is exact, rad/s -> units -> rad/s within half a unit") {
  const DriveScaling s = odd_scaling();
  const double half_unit_radps =
      0.5 / s.velocity_units_per_count_per_s / s.steer_encoder_counts_per_rev * 2 * kPi;
  for (std::int32_t units : {0, 1, -1, 7, -4000, 123456, -2000000}) {
    CHECK(s.velocity_units_from_radps(s.radps_from_velocity_units(units)) == units);
  }
  for (double radps : {0.0, 1e-4, -0.37, 1.0, -5.235987755982989, 12.5}) {
    CHECK(std::abs(s.radps_from_velocity_units(s.velocity_units_from_radps(radps)) - radps) <=
          half_unit_radps);
  }
  // One steer revolution per second = counts_per_rev counts/s = counts_per_rev x units per count/s.
  CHECK(s.velocity_units_from_radps(2 * kPi) == 4000);
  CHECK(s.velocity_units_from_radps(-2 * kPi) == -4000);
}

TEST_CASE("velocity: saturated to int32, a non-finite rate is 0") {
  const DriveScaling s;  // defaults: 152000 counts/rev, 1 unit per count/s
  CHECK(s.velocity_units_from_radps(1e12) == std::numeric_limits<std::int32_t>::max());
  CHECK(s.velocity_units_from_radps(-1e12) == std::numeric_limits<std::int32_t>::min());
  CHECK(s.velocity_units_from_radps(std::numeric_limits<double>::quiet_NaN()) == 0);
  CHECK(s.velocity_units_from_radps(std::numeric_limits<double>::infinity()) == 0);
  CHECK(s.velocity_units_from_radps(-1.0) == -24192);  // -152000 / 2 pi = -24191.55, rounded to nearest
}

TEST_CASE(
    "torque: units -> N m -> units is exact, N m -> units -> N m within half a unit, int16 saturation") {
  const DriveScaling s = odd_scaling();
  const double half_unit_Nm = 0.5 / s.torque_actual_units_per_rated * s.rated_torque_Nm;
  for (int u : {0, 1, -1, 999, -1000, 1000, 32767, -32768}) {
    const auto units = static_cast<std::int16_t>(u);
    CHECK(s.torque_units_from_Nm(s.torque_Nm_from_units(units)) == units);
  }
  for (double t : {0.0, 0.01, -1.2345, 3.5, -3.5, 100.0}) {
    CHECK(std::abs(s.torque_Nm_from_units(s.torque_units_from_Nm(t)) - t) <= half_unit_Nm);
  }
  CHECK(s.torque_units_from_Nm(3.5) == 1000);   // rated torque = 1000 per mille
  CHECK(s.torque_units_from_Nm(1e6) == 32767);  // no rated-torque limit here: the object's width
  CHECK(s.torque_units_from_Nm(-1e6) == -32768);
  CHECK(s.torque_units_from_Nm(std::numeric_limits<double>::quiet_NaN()) == 0);
}

TEST_CASE("position: the zero offset is added one way and removed the other") {
  const DriveScaling s = odd_scaling();
  for (std::int64_t enc : {0, 1, -1, 10000, -40000, 123456}) {
    const std::int64_t pos = s.position_counts_from_encoder_counts(enc);
    CHECK(pos == enc - 1234);
    CHECK(s.rad_from_position_counts(pos) == doctest::Approx(static_cast<double>(enc) / 40000.0 * 2 * kPi));
  }
  CHECK(s.rad_from_position_counts(s.steer_angle_zero_counts) == 0.0);
  CHECK(s.rad_from_position_counts(s.steer_angle_zero_counts + 10000) == doctest::Approx(kPi / 2));
}

TEST_CASE(
    "steer torque: counts -> N m -> counts is exact, N m -> counts -> N m within half a count, int16 "
    "saturation") {
  CanRigConfig c;
  c.steer_torque_Nm_per_count = -0.015;  // a negative scale (the sensor mounted the other way) and an offset
  c.steer_torque_zero_counts = 37;
  const SteerTorqueScaling s = SteerTorqueScaling::from(c);
  CHECK(s.Nm_per_count == -0.015);
  CHECK(s.zero_counts == 37);
  for (int n : {37, 0, 1, -1, 2047, -2048, 32767, -32768}) {
    const auto counts = static_cast<std::int16_t>(n);
    CHECK(s.counts_from_Nm(s.Nm_from_counts(counts)) == counts);
  }
  for (double t : {0.0, 0.004, -1.2345, 10.0, -43.0}) {
    CHECK(std::abs(s.Nm_from_counts(s.counts_from_Nm(t)) - t) <= 0.5 * 0.015);
  }
  CHECK(s.Nm_from_counts(37) == 0.0);  // the zero offset is removed
  CHECK(s.counts_from_Nm(0.0) == 37);
  CHECK(s.Nm_from_counts(137) == doctest::Approx(-1.5));
  CHECK(s.counts_from_Nm(1e6) == -32768);  // the negative scale turns a large torque into the low rail
  CHECK(s.counts_from_Nm(-1e6) == 32767);
  CHECK(s.counts_from_Nm(std::numeric_limits<double>::quiet_NaN()) == 0);
  CHECK(s.counts_from_Nm(std::numeric_limits<double>::infinity()) == 0);
  // The defaults are rig-facts.md's: 43 N m at 2048 counts.
  CHECK(SteerTorqueScaling{}.Nm_from_counts(2048) == doctest::Approx(43.0));
}
