// VirtualRig behind hal::Rig: state machine as a drive, health flags, fault injection, end-stop, determinism,
// recovery of the rider's torque from the sensor (eq. 2-3).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "bikesim/sim/virtual_rig.hpp"

using namespace bikesim;
using namespace bikesim::sim;

namespace {
constexpr std::uint64_t kMs = 1'000'000;

// A rider that applies a fixed function of time.
class FunctionRider final : public Rider {
 public:
  explicit FunctionRider(double (*f)(double)) : f_(f) {}
  double torque(double t_s, const RiderView& /*view*/) override { return f_(t_s); }

 private:
  double (*f_)(double);
};

std::vector<double> trace(std::uint64_t seed, int cycles) {
  VirtualRigConfig cfg;
  cfg.seed = seed;
  cfg.rider.kind = RiderConfig::Kind::kBalance;
  VirtualRig rig(cfg, std::make_unique<BalanceRider>(cfg.rider));
  REQUIRE(rig.start());
  REQUIRE(rig.enable_now());
  std::vector<double> out;
  for (int k = 0; k < cycles; ++k) {
    const auto m = rig.read();
    out.insert(out.end(),
               {m.steer_torque_Nm, m.steer_angle_rad, m.speed_mps, m.motor_torque_Nm, m.steer_rate_radps});
    rig.command(0.5 * std::sin(0.01 * k));
    hal::Rig::VirtualView v;
    v.roll_rad = 0.1 * std::sin(0.003 * k);
    rig.present(v);
    rig.end_cycle(kMs);
  }
  return out;
}
}  // namespace

TEST_CASE("determinism: same seed -> bit-identical trace, different seed -> different noise") {
  const auto a = trace(11, 1500);
  const auto b = trace(11, 1500);
  const auto c = trace(12, 1500);
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  int torque_differs = 0;
  for (std::size_t i = 0; i < a.size(); i += 5) torque_differs += a[i] != c[i] ? 1 : 0;
  CHECK(torque_differs > 100);
}

TEST_CASE("virtual rig: start/enable/disable/fault behave as a drive") {
  VirtualRigConfig cfg;
  cfg.torque_sensor.torque_noise_std_Nm = 0.0;
  VirtualRig rig(cfg);
  CHECK_FALSE(rig.enable_now());  // before start
  CHECK(rig.fault().kind == hal::RigFaultKind::kNotStarted);
  CHECK(rig.describe(rig.fault()).find("before start") != std::string::npos);
  REQUIRE(rig.start());
  CHECK(rig.status() == hal::RigStatus::kDisabled);
  CHECK((rig.read().health & hal::kDriveNotEnabled) != 0);

  rig.command(1.0);  // ignored: disabled
  for (int k = 0; k < 50; ++k) rig.end_cycle(kMs);
  CHECK(rig.read().steer_rate_radps == 0.0);

  REQUIRE(rig.enable_now());
  CHECK(rig.status() == hal::RigStatus::kEnabled);
  for (int k = 0; k < 100; ++k) {
    rig.command(1.0);
    rig.end_cycle(kMs);
  }
  auto m = rig.read();
  CHECK(m.health == hal::kHealthOk);
  CHECK(m.steer_rate_radps == doctest::Approx(1.0).epsilon(0.01));
  CHECK(m.sample_time_ns == 150 * kMs);

  SUBCASE("disable: quick stop, then the drive is disabled") {
    rig.request_disable(false);
    CHECK(rig.status() == hal::RigStatus::kDisabling);
    for (int k = 0; k < 100; ++k) {
      rig.command(1.0);  // ignored
      rig.end_cycle(kMs);
    }
    m = rig.read();
    CHECK(std::abs(m.steer_rate_radps) < 0.02);
    CHECK(m.motor_torque_Nm == 0.0);
    CHECK((m.health & hal::kDriveNotEnabled) != 0);
    CHECK(rig.status() == hal::RigStatus::kDisabled);  // the quick stop has ended
  }
  SUBCASE("fault from the loop: stop, disable, keep measuring; request_enable() acknowledges") {
    rig.request_disable(true);
    CHECK(rig.status() == hal::RigStatus::kFault);
    for (int k = 0; k < 100; ++k) rig.end_cycle(kMs);
    m = rig.read();
    CHECK(std::abs(m.steer_rate_radps) < 0.02);
    CHECK(m.sample_time_ns == 250 * kMs);  // still measuring
    rig.request_disable(false);            // safe in any state, keeps the fault
    CHECK(rig.status() == hal::RigStatus::kFault);
    rig.request_enable();
    CHECK(rig.status() == hal::RigStatus::kEnabling);  // carried out at the next read()
    (void)rig.read();
    CHECK(rig.status() == hal::RigStatus::kEnabled);
    CHECK(rig.status() == hal::RigStatus::kEnabled);
  }
  SUBCASE("injected drive fault: quick stop, kDriveFault + EMCY code, enable refused until cleared") {
    FaultInjection f;
    f.drive_fault = true;
    f.drive_fault_code = 0x2310;
    rig.inject(f);
    for (int k = 0; k < 100; ++k) {
      rig.command(1.0);
      rig.end_cycle(kMs);
    }
    CHECK(rig.status() == hal::RigStatus::kFault);
    m = rig.read();
    CHECK((m.health & hal::kDriveFault) != 0);
    CHECK(m.fault_code == 0x2310);
    CHECK(std::abs(m.steer_rate_radps) < 0.02);
    CHECK_FALSE(rig.enable_now());
    CHECK(rig.fault().kind == hal::RigFaultKind::kInjectedDriveFault);
    CHECK(rig.describe(rig.fault()).find("0x2310") != std::string::npos);
    rig.inject(FaultInjection{});
    CHECK(rig.enable_now());
    CHECK(rig.read().fault_code == 0);
  }
  SUBCASE("stale sensors repeat their last value and set their health bit") {
    const auto before = rig.read();
    FaultInjection f;
    f.steer_encoder_stale = true;
    f.torque_sensor_stale = true;
    f.speed_stale = true;
    rig.inject(f);
    for (int k = 0; k < 50; ++k) {
      rig.command(1.0);
      rig.end_cycle(kMs);
    }
    m = rig.read();
    CHECK((m.health & hal::kSteerAngleStale) != 0);
    CHECK((m.health & hal::kSteerTorqueStale) != 0);
    CHECK((m.health & hal::kSpeedStale) != 0);
    CHECK(m.steer_angle_rad == before.steer_angle_rad);
    CHECK(m.steer_torque_Nm == before.steer_torque_Nm);
    CHECK(m.speed_mps == before.speed_mps);
    CHECK(m.sample_time_ns == before.sample_time_ns + 50 * kMs);
    rig.inject(FaultInjection{});
    m = rig.read();
    CHECK(m.health == hal::kHealthOk);
    CHECK(m.steer_angle_rad != before.steer_angle_rad);
  }
  SUBCASE("end-stop: beyond the mechanical limit is reported") {
    for (int k = 0; k < 3000 && !rig.beyond_end_stop(); ++k) {
      rig.command(3.0);
      rig.end_cycle(kMs);
    }
    CHECK(rig.beyond_end_stop());
    CHECK(rig.end_stop_cycles() > 0);
    m = rig.read();
    CHECK(m.fault_code == kFaultCodeEndStop);
    CHECK(m.steer_angle_rad > cfg.steering.end_stop_angle_rad);
    CHECK(m.steer_angle_rad < cfg.steering.end_stop_angle_rad + 0.05);  // the stop holds against the drive
  }
}

TEST_CASE("virtual rig: invalid config or injected start failure -> start() false with a reason") {
  VirtualRigConfig cfg;
  cfg.torque_sensor.adc_zero_counts = 4096;  // beyond its 12 bits: a relation check_virtual_rig makes
  VirtualRig bad(cfg);
  CHECK_FALSE(bad.start());
  CHECK(std::string(bad.error()).find("torque_sensor.adc_zero_counts") != std::string::npos);
  VirtualRig rig{VirtualRigConfig{}};
  FaultInjection f;
  f.fail_start = true;
  rig.inject(f);
  CHECK_FALSE(rig.start());
  f = {};
  f.fail_enable = true;
  rig.inject(f);
  CHECK(rig.start());
  CHECK_FALSE(rig.enable_now());
}

TEST_CASE("torque sensor saturation sets kSensorOutOfRange") {
  VirtualRigConfig cfg;
  VirtualRig rig(cfg, std::make_unique<FunctionRider>([](double) { return 120.0; }));
  REQUIRE(rig.start());
  REQUIRE(rig.enable_now());
  for (int k = 0; k < 20; ++k) {
    rig.command(0.0);
    rig.end_cycle(kMs);
  }
  const auto m = rig.read();
  CHECK((m.health & hal::kSensorOutOfRange) != 0);
  CHECK(std::abs(m.steer_torque_Nm) <= 43.0);
}

TEST_CASE("quasi-static: T_delta = I_u delta'' - T_S recovers the rider's torque (spring and rigid)") {
  for (auto coupling :
       {SteeringAssemblyConfig::Coupling::kSpring, SteeringAssemblyConfig::Coupling::kRigid}) {
    CAPTURE(static_cast<int>(coupling));
    VirtualRigConfig cfg;  // with the default noise 0.02 N m per ADC sample
    cfg.steering.coupling = coupling;
    VirtualRig rig(
        cfg, std::make_unique<FunctionRider>([](double t) { return 3.0 * std::sin(2.0 * kPi * 0.3 * t); }));
    REQUIRE(rig.start());
    REQUIRE(rig.enable_now());
    const double I_u = cfg.steering.upper_inertia_kgm2;
    double sum2 = 0.0, max_err = 0.0;
    int n = 0;
    std::vector<double> angles;
    std::vector<double> sensor;
    std::vector<double> rider;
    for (int k = 0; k < 4000; ++k) {
      const auto m = rig.read();
      angles.push_back(m.steer_angle_rad);
      sensor.push_back(m.steer_torque_Nm);
      rider.push_back(rig.last_rider_torque_Nm());
      rig.command(0.5 * std::sin(2.0 * kPi * 0.5 * k * 1e-3));  // the drive moves the handlebar slowly
      rig.end_cycle(kMs);
    }
    // delta'' from the encoder by a central difference over +-20 ms (quantization 41 urad / (20 ms)^2 = 0.1
    // rad/s^2, i.e. 0.004 N m after I_u); the rider's torque applied during (k-1, k] is compared with the
    // reading at k.
    const int w = 20;
    for (int k = 500; k + w < 4000; ++k) {
      const double accel = (angles[k + w] - 2.0 * angles[k] + angles[k - w]) / (w * w * 1e-6);
      const double recovered = I_u * accel - sensor[k];
      const double err = recovered - rider[k];
      sum2 += err * err;
      max_err = std::max(max_err, std::abs(err));
      ++n;
    }
    const double rms = std::sqrt(sum2 / n);
    MESSAGE("recovery error rms " << rms << " N m, max " << max_err << " N m");
    // Bound: quantization LSB/sqrt(12) = 0.006, noise 0.02/sqrt(5) = 0.009, the rider's torque changes by at
    // most 5.7 N m/s * 1 ms = 0.006 within a cycle: rms < 0.03, max < 0.08 (4 sigma).
    CHECK(rms < 0.03);
    CHECK(max_err < 0.08);
  }
}
