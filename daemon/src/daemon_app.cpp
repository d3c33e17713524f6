#include "daemon_app.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "bikesim/config/config.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/rt_loop.hpp"
#include "bikesim/loop/rt_setup.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/ipc/control_protocol.hpp"
#include "bikesim/ipc/control_server.hpp"
#include "bikesim/ipc/ring_status.hpp"
#include "bikesim/ipc/state_ring_reader.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"
#include "bikesim/platform/journal.hpp"
#include "bikesim/platform/log_setup.hpp"
#include "bikesim/platform/version.hpp"
#include "pose_bridge.hpp"
#include "rig_factory.hpp"
#include "ring_keeper.hpp"
#include "ring_setup.hpp"
#include "supervisor.hpp"
#include "systemd_notify.hpp"

namespace bikesim::daemon {

using loop::Controller;
using loop::LoopOptions;
using loop::RtSetupResult;

namespace {

ipc::ControlLimits control_limits(const config::Config& c) {
  ipc::ControlLimits l;
  l.max_speed_mps = c.safety.speed_max_mps;
  l.max_roll_perturbation_Nm = c.safety.perturb_roll_max_Nm;
  l.max_steer_perturbation_Nm = c.safety.perturb_steer_max_Nm;
  l.max_perturbation_duration_s = c.safety.perturb_duration_max_s;
  l.max_reset_angle_deg = std::min(c.safety.fall_roll_deg, c.safety.steer_angle_max_deg);
  return l;
}

// Test hook (documented in docs/testing.md): BIKESIM_TEST_STALL_AT_CYCLE=N makes the RT loop hang at cycle N, so
// that tests can prove that a stuck loop stops the systemd watchdog pings. Never set in production.
void stall_hook(void* context, std::uint64_t cycle) {
  const auto at = *static_cast<std::uint64_t*>(context);
  if (cycle == at) {
    for (;;) pause();
  }
}

}  // namespace

int run_daemon(const DaemonOptions& options) {
  config::Config cfg;
  try {
    cfg = config::load_config(options.config_path);
  } catch (const config::ConfigError& e) {
    platform::print_error_line(std::string("bikesimd: bad configuration: ") + e.what());
    return config::kExitConfig;
  }
  if (options.check_config) {
    std::printf("# %s: valid; effective configuration:\n", cfg.source.c_str());
    for (const auto& drop_in : cfg.drop_ins) std::printf("# with the drop-in %s\n", drop_in.c_str());
    for (const auto& line : cfg.effective) std::printf("%s\n", line.c_str());
    return kExitOk;
  }

  block_termination_signals();  // before any thread exists (the logger's too), so every thread inherits the mask
  // The RT thread never logs: an async logger thread; "<N>" priorities and no time stamp under the journal.
  platform::setup_service_logging("bikesimd", cfg.log.level);
  SystemdNotifier notifier;
  spdlog::info("bikesimd {} (git {}{}) starting: config {}, rig {}, {} Hz, speed {} m/s ({})",
               platform::build_info().version, platform::build_info().git_commit,
               platform::build_info().git_dirty ? ", dirty" : "", cfg.source,
               cfg.rig_backend, cfg.loop.rate_hz, cfg.run.speed_mps, cfg.run.speed_source);

  const RtSetupResult memory = loop::prepare_process_memory(loop::rt_setup_config(cfg.loop));
  if (!memory.memory_locked) {
    if (cfg.loop.require_rt) {
      spdlog::critical("cannot lock memory: {}; loop.require_rt = true, refusing to run", memory.problems);
      spdlog::shutdown();
      return kExitNoPermission;
    }
    spdlog::warn("running best effort (loop.require_rt = false): {}", memory.problems);
  }

  std::unique_ptr<hal::Rig> rig;
  try {
    rig = make_rig(cfg);
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    spdlog::shutdown();
    return kExitFailure;
  }
  // From here on every exit path stops the motor and disables the drive (RAII guard, also on exceptions). Only the
  // supervisor (this) thread makes the rig's lifecycle calls, and only while the RT thread is not running.
  struct DisableOnExit {
    hal::Rig& rig;
    ~DisableOnExit() { rig.stop(); }
  } disable_on_exit{*rig};

  const auto period_ns = static_cast<std::uint64_t>(std::llround(1e9 / cfg.loop.rate_hz));
  // Refuses anything at the ring path that is not a ring of ours whose writer is gone (docs/design.md §13).
  RingSetup ring_setup = create_state_ring(cfg, period_ns);
  auto& ring = ring_setup.ring;
  if (!ring) {
    spdlog::shutdown();
    return ring_setup.exit_code;
  }
  spdlog::info("state ring {} ({} slots, generation {})", cfg.ipc.ring_path, ring.value().slot_count(),
               ring.value().generation());

  // Until the RT loop takes over, a start-up thread keeps the ring's heartbeat fresh (rig boot can take seconds), so
  // that bikesimctl sees a starting daemon, not a dead one.
  std::atomic<bool> startup_done{false};
  std::thread startup_heartbeat([&ring, &startup_done] {
    while (!startup_done.load()) {
      ring.value().heartbeat_now();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  struct JoinOnExit {
    std::atomic<bool>& done;
    std::thread& thread;
    void join() {
      done.store(true);
      if (thread.joinable()) thread.join();
    }
    ~JoinOnExit() { join(); }
  } startup_heartbeat_guard{startup_done, startup_heartbeat};

  ipc::CommandQueue commands;
  ipc::OutcomeQueue outcomes;  // the loop's decisions back to the control server (its replies)
  std::atomic<bool> shutdown_requested{false};
  OwnRingStatus own_status(cfg.ipc.ring_path);
  ipc::ControlServerOptions server_options;
  server_options.socket_path = cfg.ipc.control_socket;
  server_options.group = cfg.ipc.group;
  server_options.limits = control_limits(cfg);
  server_options.idle_timeout_s = cfg.ipc.control_idle_timeout_s;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(cfg.ipc.control_socket).parent_path(), ec);
  ipc::ControlServer server(
      server_options, commands, [&own_status]() -> nlohmann::json { return own_status.json(); },
      [&shutdown_requested]() { shutdown_requested.store(true); }, &outcomes);
  if (auto started = server.start(); !started) {
    spdlog::critical("control socket: {}", started.error().message);
    spdlog::shutdown();
    return kExitFailure;
  }
  spdlog::info("control socket {}", cfg.ipc.control_socket);
  warn_if_group_missing(cfg);

  // DDS entities and their threads exist before the RT thread switches to SCHED_FIFO (threads inherit the policy).
  std::unique_ptr<PoseBridge> pose_bridge;
  if (cfg.dds.enabled) {
    try {
      pose_bridge = std::make_unique<PoseBridge>(cfg);
      pose_bridge->start();
    } catch (const std::exception& e) {
      spdlog::critical("dds: {}", e.what());
      server.stop();
      spdlog::shutdown();
      return kExitFailure;
    }
  }

  // The model (and its primed covariance) exists before the rig starts: once a CAN drive is configured it expects
  // our heartbeat and SYNCs, so nothing slow may sit between rig start, enable and the first RT cycle.
  Controller controller(loop::controller_config(cfg), *rig);
  notifier.status("starting the rig");
  if (!rig->start()) {
    spdlog::critical("rig start failed: {}", rig->error());
    server.stop();
    spdlog::shutdown();
    return kExitFailure;
  }
  if (!cfg.run.enable_drive) {
    spdlog::warn("run.enable_drive = false: the drive stays disabled (handlebars free, model idle in READY)");
  }
  controller.begin();  // requests the drive's enable: the loop's first cycles carry it out (CONFIGURING)

  LoopOptions loop_options;
  loop_options.period_ns = period_ns;
  loop_options.max_consecutive_overruns = cfg.loop.max_consecutive_overruns;
  if (options.duration_s > 0.0) {
    loop_options.max_cycles = static_cast<std::uint64_t>(std::llround(options.duration_s * cfg.loop.rate_hz));
  }
  RtLoop loop(controller, loop_options, &ring.value(), &commands, &outcomes);
  std::uint64_t stall_at = 0;
  if (const char* s = std::getenv("BIKESIM_TEST_STALL_AT_CYCLE")) {
    stall_at = std::strtoull(s, nullptr, 10);
    spdlog::warn("test hook BIKESIM_TEST_STALL_AT_CYCLE={}: the loop will hang there", stall_at);
    loop.set_cycle_hook(stall_hook, &stall_at);
  }

  startup_heartbeat_guard.join();  // from here on only the RT loop writes the ring

  // The RT thread: SCHED_FIFO is set on it alone, after every other thread (logger, socket) exists.
  std::atomic<int> rt_status{0};  // 0 pending, 1 running, 2 refused
  RtSetupResult rt_setup;
  std::thread rt_thread([&] {
    rt_setup = loop::prepare_rt_thread(loop::rt_setup_config(cfg.loop));
    if (!rt_setup.complete() && cfg.loop.require_rt) {
      rt_status.store(2);
      return;
    }
    rt_status.store(1);
    loop.run();
  });
  while (rt_status.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (rt_status.load() == 2) {
    rt_thread.join();
    spdlog::critical("real-time set-up failed: {}; loop.require_rt = true, refusing to run", rt_setup.problems);
    server.stop();
    spdlog::shutdown();
    return kExitNoPermission;
  }
  if (!rt_setup.complete()) spdlog::warn("running best effort (loop.require_rt = false): {}", rt_setup.problems);
  if (!loop::kernel_is_preempt_rt()) spdlog::info("kernel is not PREEMPT_RT: expect larger wake-up latencies");

  int boot_signal = 0;
  if (const auto boot = await_enabled(loop, boot_signal); boot == core::RunState::kFault ||
                                                          boot == core::RunState::kStopped) {
    loop.stop();
    rt_thread.join();
    rig->stop();
    if (boot == core::RunState::kFault) {
      spdlog::critical("drive enable failed: {}", rig->describe(loop.progress().rig_fault()));
    }
    spdlog::info("motor stopped, drive disabled");
    server.stop();
    spdlog::shutdown();
    return (boot_signal != 0 || controller.shutdown_requested()) ? kExitOk : kExitFailure;
  }

  notifier.ready(fmt::format("running: rig {} {}, {} Hz", cfg.rig_backend,
                             cfg.run.enable_drive ? "enabled" : "with the drive disabled", cfg.loop.rate_hz));
  spdlog::info("ready: loop running at {} Hz", cfg.loop.rate_hz);

  // A shutdown command stops the loop from inside (the loop sees it); the callback only records it.
  const SupervisorResult sup = supervise(loop, notifier, *rig);
  rt_thread.join();
  notifier.stopping("stopping: motor stopped, drive disabled");
  rig->stop();
  spdlog::info("motor stopped, drive disabled");
  if (pose_bridge) pose_bridge->stop();
  server.stop();

  const core::LoopCounters& c = loop.counters();
  const auto final_state = controller.state();
  spdlog::info("wake-up latency_us p50={:.0f} p99={:.0f} p99.9={:.0f} max={:.1f} over {} cycles",
               ipc::latency_percentile_us(c, 0.50), ipc::latency_percentile_us(c, 0.99),
               ipc::latency_percentile_us(c, 0.999), static_cast<double>(c.max_latency_ns) * 1e-3, c.cycles);
  spdlog::info("stopped{}: {} cycles, {} overruns, max wake-up latency {:.1f} us, final state {}{}",
               sup.signal ? fmt::format(" by signal {}", sup.signal) : std::string(shutdown_requested ? " by command" : ""),
               c.cycles, c.overruns, static_cast<double>(c.max_latency_ns) * 1e-3, core::to_string(final_state),
               final_state == core::RunState::kFault
                   ? fmt::format(" ({})", core::to_string(controller.fault_code()))
                   : std::string());
  spdlog::shutdown();
  return kExitOk;
}

}  // namespace bikesim::daemon
