// The RT loop with the virtual rig and a real shared-memory ring: no allocation inside the loop, commands
// reach the controller through the SPSC queue, and the overrun policy skips missed periods while keeping the
// phase.
#include <doctest/doctest.h>

#include <stdexcept>
#include <thread>

#include "allocation_counter.hpp"
#include "bikesim/config/config.hpp"
#include "bikesim/ipc/state_ring_reader.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/rt_loop.hpp"
#include "child_process.hpp"
#include "virtual_loop_fixture.hpp"

using namespace bikesim;

using test::VirtualLoopFixture;

TEST_CASE(
    "2000 cycles of the RT loop (controller, virtual rig, ring publish, command queue) allocate nothing") {
  VirtualLoopFixture f("[run]\ninitial_state_deg = [5, 0, 0, 0]\n");
  loop::Controller& controller = f.controller;
  const std::string path = "/dev/shm/" + test::unique_name("bikesim-test-loop");
  ipc::RingWriterOptions options;
  options.slot_count = 4096;
  options.group = "";
  auto ring = ipc::StateRingWriter::create(path, options);
  REQUIRE(ring.ok());
  ipc::CommandQueue queue;
  ipc::ControlCommand perturb;
  perturb.kind = ipc::CommandKind::kPerturb;
  perturb.amplitude_Nm = 5.0;
  perturb.duration_s = 0.1;
  perturb.seq = 1;
  REQUIRE(queue.try_push(perturb));

  loop::LoopOptions loop_options;
  loop_options.max_cycles = 2000;
  loop_options.max_consecutive_overruns = 1000000;  // this machine is shared: do not fault on its noise
  loop::RtLoop loop(controller, loop_options, &ring.value(), &queue);
  {
    test::AllocationCounter counter;
    loop.run();
    CHECK(counter.allocations() == 0);
  }
  CHECK(loop.counters().cycles == 2000);
  CHECK(ring.value().published() == 2000);
  CHECK(controller.record().command_ack == 1);

  auto reader = ipc::StateRingReader::attach(path);
  REQUIRE(reader.ok());
  core::CycleRecord latest;
  REQUIRE(reader.value().latest(latest));
  CHECK(latest.cycle == 1999);
}

namespace {
void slow_cycle(void* /*context*/, std::uint64_t cycle) {
  if (cycle == 10) std::this_thread::sleep_for(std::chrono::microseconds(3500));  // 3.5 periods late
}
// Runs the fixture's controller without ring or command queue for `max_cycles`, `hook` called every cycle.
core::LoopCounters run_with_hook(VirtualLoopFixture& f, std::uint64_t max_cycles, int max_overruns,
                                 void (*hook)(void*, std::uint64_t)) {
  loop::LoopOptions loop_options;
  loop_options.max_cycles = max_cycles;
  loop_options.max_consecutive_overruns = max_overruns;
  loop::RtLoop loop(f.controller, loop_options, nullptr, nullptr);
  loop.set_cycle_hook(hook, nullptr);
  loop.run();
  return loop.counters();
}
}  // namespace

TEST_CASE("overrun policy: a 3.5 ms stall skips the missed periods, keeps the phase, and counts them") {
  VirtualLoopFixture f;
  const core::LoopCounters counters = run_with_hook(f, 100, 1000000, slow_cycle);
  CHECK(counters.cycles == 100);
  // At least the 3 whole periods of the stall are skipped (more only if this shared machine adds its own
  // delays).
  CHECK(counters.overruns >= 3);
  CHECK(counters.overrun_events >= 1);
}

TEST_CASE("consecutive overruns beyond the configured limit end in FAULT (motor stopped, drive disabled)") {
  VirtualLoopFixture f;
  const loop::Controller& controller = f.controller;
  run_with_hook(f, 10, 3,
                [](void*, std::uint64_t) { std::this_thread::sleep_for(std::chrono::microseconds(1500)); });
  CHECK(controller.state() == core::RunState::kFault);
  CHECK(controller.fault_code() == core::FaultCode::kOverruns);
  CHECK(f.rig.status() != hal::RigStatus::kEnabled);
}
