#pragma once
// bikesimd's composition root: the parts of a running daemon, brought up in order by the constructor and torn
// down in reverse by the destructor (RAII), on every path: a set-up step that throws, a failed boot, a
// signal, a shutdown command, --duration. The rig is stopped (motor stopped, drive disabled) last, after the
// RT thread was joined.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/hal/rig.hpp"
#include "bikesim/ipc/control_server.hpp"
#include "bikesim/ipc/state_ring_writer.hpp"
#include "bikesim/loop/controller.hpp"
#include "bikesim/loop/rt_loop.hpp"
#include "pose_bridge.hpp"
#include "ring_keeper.hpp"
#include "rt_thread.hpp"
#include "startup_heartbeat.hpp"
#include "supervisor.hpp"
#include "systemd_notify.hpp"

namespace bikesim::daemon {

struct DaemonOptions {
  std::string config_path;
  bool check_config = false;
  double duration_s = 0.0;  // 0: until SIGTERM/SIGINT or a shutdown command
};

// Process-wide, before the Daemon and any thread exist: the termination signals blocked (every thread
// inherits the mask), the service logger, the start-up line.
void start_service_logging(const config::Config& cfg);

class Daemon {
 public:
  enum class End {
    kStopped,       // a signal, a shutdown command or --duration; also a signal while the drive enabled
    kEnableFailed,  // the drive's enable failed at boot (or the loop ended before it completed)
  };

  // Brings the daemon up to a running RT loop whose first cycles enable the drive. A step that fails throws
  // SetupError (or the step's own std::exception); what was already up is torn down in reverse order.
  Daemon(const config::Config& cfg, const DaemonOptions& options);
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  ~Daemon();

  // Waits for the drive's enable, then supervises the loop until it ends, and stops everything.
  [[nodiscard]] End run();

 private:
  void lock_memory();
  void open_ring();
  void start_control_server();
  void start_dds();
  void start_rig();
  void make_loop();
  void start_rt_thread();
  End stop_after_failed_boot(core::RunState boot, int signal);
  void log_summary(const SupervisorResult& sup) const;

  const config::Config& cfg_;
  const DaemonOptions options_;
  const std::uint64_t period_ns_;
  SystemdNotifier notifier_;
  std::unique_ptr<hal::Rig> rig_;
  // From here on every exit path stops the motor and disables the drive. Only the supervisor (this) thread
  // makes the rig's lifecycle calls, and only while the RT thread is not running.
  struct StopRig {
    std::unique_ptr<hal::Rig>& rig;
    ~StopRig() {
      if (rig) rig->stop();
    }
  } stop_rig_{rig_};
  std::optional<ipc::StateRingWriter> ring_;
  StartupHeartbeat startup_heartbeat_;
  ipc::CommandQueue commands_;
  ipc::OutcomeQueue outcomes_;  // the loop's decisions back to the control server (its replies)
  std::atomic<bool> shutdown_requested_{false};
  OwnRingStatus own_status_;
  std::optional<ipc::ControlServer> server_;
  std::unique_ptr<PoseBridge> pose_bridge_;
  std::optional<loop::Controller> controller_;
  std::optional<loop::RtLoop> loop_;
  std::uint64_t stall_at_cycle_ = 0;
  RtThread rt_thread_;  // the last member: stopped and joined first
};

}  // namespace bikesim::daemon
