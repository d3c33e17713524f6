#pragma once
// The master (CanRig) against the rig emulator (drive + sensor node + hal/sim plant) on an in-process bus, in
// virtual time: the set-up the in-process CAN tests and the CAN fuzzer share. Endpoint 0 is the master, 1 the
// emulator, any further ones are the test's. Adjust `ecfg` (and add faults) before power_on().
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bikesim/can/can_rig.hpp"
#include "bikesim/rig/rig_emulator.hpp"
#include "test_canopen_support.hpp"

namespace bikesim::test {

struct InProcessRig {
  // keep_log: the emulator's log lines go to `log` (they allocate: not where a test counts allocations).
  explicit InProcessRig(bool keep_log = false, std::size_t endpoints = 2)
      : keep_log_(keep_log), medium(endpoints) {}

  // Powers the emulator on (its faults first), pumps it from the clock, and makes the master (not started).
  void power_on(const std::vector<rig::FaultEvent>& faults = {}) {
    emu = std::make_unique<rig::RigEmulator>(medium.endpoint(1), ecfg, nullptr, [this](const std::string& s) {
      if (keep_log_) log.push_back(s);
    });
    emu->add_faults(faults);
    emu->power_on(clock.now_ns());
    clock.pump = [this](std::uint64_t t) { emu->poll(t); };
    rig = std::make_unique<can::CanRig>(medium.endpoint(0), clock, ecfg.can);
  }
  // One loop cycle as the daemon runs it: read, `command` (the velocity or torque command of the test),
  // end_cycle, then `period_ns` of virtual time (the emulator runs in it). Returns what read() gave.
  template <class Command>
  hal::RigMeasurement run_cycle(std::uint64_t period_ns, Command&& command) {
    const hal::RigMeasurement m = rig->read();
    command();
    rig->end_cycle(period_ns);
    clock.sleep_for_ns(period_ns);
    return m;
  }
  [[nodiscard]] bool logged(const std::string& what) const {
    for (const auto& l : log) {
      if (l.find(what) != std::string::npos) return true;
    }
    return false;
  }

 private:
  bool keep_log_;

 public:
  can::LoopbackMedium medium;
  SimClock clock{&medium};
  rig::RigEmulatorConfig ecfg;
  std::vector<std::string> log;
  std::unique_ptr<rig::RigEmulator> emu;
  std::unique_ptr<can::CanRig> rig;
};

}  // namespace bikesim::test
