#include "daemon.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "bikesim/daemon/rig_factory.hpp"
#include "bikesim/ipc/ring_status.hpp"
#include "bikesim/loop/from_config.hpp"
#include "bikesim/loop/rt_setup.hpp"
#include "bikesim/platform/log_setup.hpp"
#include "bikesim/platform/version.hpp"
#include "ring_setup.hpp"
#include "setup_error.hpp"

namespace bikesim::daemon {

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

// Test hook (documented in docs/testing.md): BIKESIM_TEST_STALL_AT_CYCLE=N makes the RT loop hang at cycle N,
// so that tests can prove that a stuck loop stops the systemd watchdog pings. Never set in production.
void stall_hook(void* context, std::uint64_t cycle) {
  const auto at = *static_cast<std::uint64_t*>(context);
  if (cycle == at) {
    for (;;) pause();
  }
}

}  // namespace

void start_service_logging(const config::Config& cfg) {
  block_termination_signals();  // before any thread exists (the logger's too), so every thread inherits the
                                // mask
  // The RT thread never logs: an async logger thread; "<N>" priorities and no time stamp under the journal.
  platform::setup_service_logging("bikesimd", cfg.log.level);
  spdlog::info("bikesimd {} (git {}{}) starting: config {}, rig {}, {} Hz, speed {} m/s ({})",
               platform::build_info().version, platform::build_info().git_commit,
               platform::build_info().git_dirty ? ", dirty" : "", cfg.source, cfg.rig_backend,
               cfg.loop.rate_hz, cfg.run.speed_mps, cfg.run.speed_source);
}

Daemon::Daemon(const config::Config& cfg, const DaemonOptions& options)
    : cfg_(cfg),
      options_(options),
      period_ns_(static_cast<std::uint64_t>(std::llround(1e9 / cfg.loop.rate_hz))),
      own_status_(cfg.ipc.ring_path) {
  lock_memory();
  rig_ = make_rig(cfg_);
  open_ring();
  startup_heartbeat_.start(*ring_);
  start_control_server();
  start_dds();
  // The model (and its primed covariance) exists before the rig starts: once a CAN drive is configured it
  // expects our heartbeat and SYNCs, so nothing slow may sit between rig start, enable and the first RT
  // cycle.
  controller_.emplace(loop::controller_config(cfg_), *rig_);
  start_rig();
  make_loop();
  startup_heartbeat_.stop();  // from here on only the RT loop writes the ring
  start_rt_thread();
}

// The members' destructors, in reverse order: the RT thread stopped and joined, the DDS bridge and the
// control socket closed, the ring removed, and the rig stopped.
Daemon::~Daemon() = default;

void Daemon::lock_memory() {
  const loop::RtSetupResult memory = loop::prepare_process_memory(loop::rt_setup_config(cfg_.loop));
  if (memory.memory_locked) return;
  if (cfg_.loop.require_rt) {
    throw SetupError(
        SetupError::Kind::kNoRtPrivilege,
        fmt::format("cannot lock memory: {}; loop.require_rt = true, refusing to run", memory.problems));
  }
  spdlog::warn("running best effort (loop.require_rt = false): {}", memory.problems);
}

// Refuses anything at the ring path that is not a ring of ours whose writer is gone (docs/design.md §13).
void Daemon::open_ring() {
  ring_.emplace(create_state_ring(cfg_, period_ns_));
  spdlog::info("state ring {} ({} slots, generation {})", cfg_.ipc.ring_path, ring_->slot_count(),
               ring_->generation());
}

void Daemon::start_control_server() {
  ipc::ControlServerOptions server_options;
  server_options.socket_path = cfg_.ipc.control_socket;
  server_options.group = cfg_.ipc.group;
  server_options.limits = control_limits(cfg_);
  server_options.idle_timeout_s = cfg_.ipc.control_idle_timeout_s;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(cfg_.ipc.control_socket).parent_path(), ec);
  server_.emplace(
      server_options, commands_, [this]() -> nlohmann::json { return own_status_.json(); },
      [this]() { shutdown_requested_.store(true); }, &outcomes_);
  if (auto started = server_->start(); !started) {
    throw SetupError(SetupError::Kind::kFailure, "control socket: " + started.error().message);
  }
  spdlog::info("control socket {}", cfg_.ipc.control_socket);
  warn_if_group_missing(cfg_);
}

// DDS entities and their threads exist before the RT thread switches to SCHED_FIFO (threads inherit the
// policy).
void Daemon::start_dds() {
  if (!cfg_.dds.enabled) return;
  try {
    pose_bridge_ = std::make_unique<PoseBridge>(cfg_);
    pose_bridge_->start();
  } catch (const std::exception& e) {
    throw SetupError(SetupError::Kind::kFailure, std::string("dds: ") + e.what());
  }
}

void Daemon::start_rig() {
  notifier_.status("starting the rig");
  if (!rig_->start()) throw SetupError(SetupError::Kind::kFailure, "rig start failed: " + rig_->error());
  if (!cfg_.run.enable_drive) {
    spdlog::warn("run.enable_drive = false: the drive stays disabled (handlebars free, model idle in READY)");
  }
  controller_->begin();  // requests the drive's enable: the loop's first cycles carry it out (CONFIGURING)
}

void Daemon::make_loop() {
  loop::LoopOptions loop_options;
  loop_options.period_ns = period_ns_;
  loop_options.max_consecutive_overruns = cfg_.loop.max_consecutive_overruns;
  if (options_.duration_s > 0.0) {
    loop_options.max_cycles =
        static_cast<std::uint64_t>(std::llround(options_.duration_s * cfg_.loop.rate_hz));
  }
  loop_.emplace(*controller_, loop_options, &*ring_, &commands_, &outcomes_);
  if (const char* s = std::getenv("BIKESIM_TEST_STALL_AT_CYCLE")) {
    stall_at_cycle_ = std::strtoull(s, nullptr, 10);
    spdlog::warn("test hook BIKESIM_TEST_STALL_AT_CYCLE={}: the loop will hang there", stall_at_cycle_);
    loop_->set_cycle_hook(stall_hook, &stall_at_cycle_);
  }
}

void Daemon::start_rt_thread() {
  const loop::RtSetupResult rt_setup =
      rt_thread_.start(*loop_, loop::rt_setup_config(cfg_.loop), cfg_.loop.require_rt);
  if (!rt_thread_.running()) {
    throw SetupError(SetupError::Kind::kNoRtPrivilege,
                     fmt::format("real-time set-up failed: {}; loop.require_rt = true, refusing to run",
                                 rt_setup.problems));
  }
  if (!rt_setup.complete())
    spdlog::warn("running best effort (loop.require_rt = false): {}", rt_setup.problems);
  if (!loop::kernel_is_preempt_rt())
    spdlog::info("kernel is not PREEMPT_RT: expect larger wake-up latencies");
}

Daemon::End Daemon::run() {
  int boot_signal = 0;
  if (const auto boot = await_enabled(*loop_, boot_signal);
      boot == core::RunState::kFault || boot == core::RunState::kStopped) {
    return stop_after_failed_boot(boot, boot_signal);
  }
  notifier_.ready(fmt::format("running: rig {} {}, {} Hz", cfg_.rig_backend,
                              cfg_.run.enable_drive ? "enabled" : "with the drive disabled",
                              cfg_.loop.rate_hz));
  spdlog::info("ready: loop running at {} Hz", cfg_.loop.rate_hz);

  // A shutdown command stops the loop from inside (the loop sees it); the callback only records it.
  const SupervisorResult sup = supervise(*loop_, notifier_, *rig_);
  rt_thread_.join();
  notifier_.stopping("stopping: motor stopped, drive disabled");
  rig_->stop();
  spdlog::info("motor stopped, drive disabled");
  if (pose_bridge_) pose_bridge_->stop();
  server_->stop();
  log_summary(sup);
  return End::kStopped;
}

// The drive's enable failed (FAULT), or a signal / the loop's end came first (STOPPED).
Daemon::End Daemon::stop_after_failed_boot(core::RunState boot, int signal) {
  loop_->stop();
  rt_thread_.join();
  rig_->stop();
  if (boot == core::RunState::kFault) {
    spdlog::critical("drive enable failed: {}", rig_->describe(loop_->progress().rig_fault()));
  }
  spdlog::info("motor stopped, drive disabled");
  server_->stop();
  return (signal != 0 || controller_->shutdown_requested()) ? End::kStopped : End::kEnableFailed;
}

void Daemon::log_summary(const SupervisorResult& sup) const {
  const core::LoopCounters& c = loop_->counters();
  const auto final_state = controller_->state();
  spdlog::info("wake-up latency_us p50={:.0f} p99={:.0f} p99.9={:.0f} max={:.1f} over {} cycles",
               ipc::latency_percentile_us(c, 0.50), ipc::latency_percentile_us(c, 0.99),
               ipc::latency_percentile_us(c, 0.999), static_cast<double>(c.max_latency_ns) * 1e-3, c.cycles);
  const std::string by = sup.signal ? fmt::format(" by signal {}", sup.signal)
                                    : std::string(shutdown_requested_ ? " by command" : "");
  spdlog::info(
      "stopped{}: {} cycles, {} overruns, max wake-up latency {:.1f} us, final state {}{}", by, c.cycles,
      c.overruns, static_cast<double>(c.max_latency_ns) * 1e-3, core::to_string(final_state),
      final_state == core::RunState::kFault ? fmt::format(" ({})", core::to_string(controller_->fault_code()))
                                            : std::string());
}

}  // namespace bikesim::daemon
