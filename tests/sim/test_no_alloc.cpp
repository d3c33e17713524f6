// VirtualRig::read/command/end_cycle/present (and the closed loop through core::SimulatorStep) do not allocate:
// a counting global operator new / malloc hook local to this test executable.
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>

#include "bikesim/core/simulator_step.hpp"
#include "bikesim/sim/virtual_rig.hpp"
#include "closed_loop.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

void* operator new(std::size_t n) {
  count();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  count();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  count();
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  count();
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace bikesim;
using namespace bikesim::sim;

TEST_CASE("the hook counts (self-check)") {
  g_allocations = 0;
  g_counting = true;
  auto p = std::make_unique<int>(3);
  g_counting = false;
  CHECK(g_allocations.load() == 1);
}

TEST_CASE("no allocation in VirtualRig's per-cycle calls, for every rider kind and with faults") {
  for (auto kind : {RiderConfig::Kind::kHandsOff, RiderConfig::Kind::kBalance, RiderConfig::Kind::kTorqueScript}) {
    CAPTURE(static_cast<int>(kind));
    VirtualRigConfig cfg;
    cfg.rider.kind = kind;
    std::unique_ptr<Rider> rider;
    if (kind == RiderConfig::Kind::kTorqueScript) {
      cfg.rider.torque_script_path = std::string(BIKESIM_REFERENCE_DIR) + "/fig3a-rig-log.csv";
      auto script = load_torque_script(cfg.rider.torque_script_path);
      REQUIRE(script.script.has_value());
      rider = std::make_unique<TorqueScriptRider>(std::move(*script.script));
    } else {
      std::string error;
      rider = make_rider(cfg.rider, error);
    }
    VirtualRig rig(cfg, std::move(rider));
    REQUIRE(rig.start());
    REQUIRE(rig.enable());
    core::SimulatorStep step(core::BicycleParameters::benchmark(), core::SimulatorConfig{});
    core::Vector5 x0;
    x0 << 0, 0.1, 0.05, 0, 0;
    step.reset(x0, 3.0);
    g_allocations = 0;
    g_counting = true;
    for (int k = 0; k < 2000; ++k) {
      const auto m = rig.read();
      const auto& out = step.step({m.steer_torque_Nm, m.steer_angle_rad, 3.0, 0.0, 0.0});
      rig.command(out.steer_rate_command_radps);
      rig.present(test::view_of(out.x, out.speed_mps));
      rig.end_cycle(1'000'000);
      if (k == 1000) rig.fault();  // the fault path (quick stop) is RT too
      if (k == 1500) rig.disable();
      (void)rig.status();
      (void)rig.error();
    }
    g_counting = false;
    CHECK(g_allocations.load() == 0);
  }
}
