#pragma once
// CanRig: the Rig backend on CAN (docs/design.md §6). The daemon is NMT master, SYNC producer and heartbeat
// producer; the drive (CiA 402) and the sensor node answer each SYNC with their TPDOs.
// Cycle k: read() drains the frames answered to SYNC k-1 and steps the CiA 402 enable/disable machine (one
// controlword per cycle, timeouts counted in cycles of the loop's period); command() scales the rate;
// end_cycle() sends RPDO1 (controlword, target velocity) then SYNC (+ the heartbeat when due). The cycle
// calls never allocate, block, throw or format text; a fault latches as a hal::RigFault and describe() makes
// its text off the RT thread.
#include <array>
#include <cstdint>
#include <string>

#include "bikesim/can/bus_load.hpp"
#include "bikesim/can/can_bus.hpp"
#include "bikesim/can/can_rig_config.hpp"
#include "bikesim/can/cia402.hpp"
#include "bikesim/can/clock.hpp"
#include "bikesim/can/drive_scaling.hpp"
#include "bikesim/can/emcy.hpp"
#include "bikesim/can/nmt.hpp"
#include "bikesim/can/pdo.hpp"
#include "bikesim/can/sdo_blocking.hpp"
#include "bikesim/can/sdo_client.hpp"
#include "bikesim/core/foaw_estimator.hpp"
#include "bikesim/core/moving_average.hpp"
#include "bikesim/hal/rig.hpp"

namespace bikesim::can {

// Counters of what the master saw (for status/diagnostics; monotonic).
struct CanRigCounters {
  std::uint64_t cycles = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t unexpected_frames = 0;  // ids not in use
  std::uint64_t bad_dlc_frames = 0;     // known id, wrong length or RTR: counted, never used
  std::uint64_t drive_tpdo1 = 0, drive_tpdo2 = 0, sensor_tpdo1 = 0;
  std::uint64_t stale_cycles = 0;  // cycles with at least one value missing
  std::uint64_t emcy_received = 0;
  std::uint64_t tx_failures = 0;
  std::uint64_t boot_ups_seen = 0;  // boot-up messages while running (a node rebooted)
};

class CanRig final : public hal::Rig, private FrameListener {
 public:
  // `bus` and `clock` must outlive the rig. The config is validated in start().
  CanRig(CanBus& bus, Clock& clock, const CanRigConfig& config);
  ~CanRig() override;

  // Lifecycle (supervisor thread).
  bool start() override;
  void stop() override { (void)disable_blocking(); }
  [[nodiscard]] std::string error() const override { return error_; }
  [[nodiscard]] std::string describe(const hal::RigFault& fault) const override;
  // Cycle calls (RT thread).
  hal::RigMeasurement read() override;
  void command(double steer_rate_radps) override;
  void command_torque(double motor_torque_Nm) override;
  [[nodiscard]] bool torque_mode() const override { return cfg_.torque_mode; }
  void end_cycle(std::uint64_t period_ns) override;
  void request_enable() override;
  void request_disable(bool fault) override;
  [[nodiscard]] hal::RigStatus status() const override { return status_; }
  [[nodiscard]] hal::RigFault fault() const override { return fault_; }

  // Lifecycle, for tools and tests that run no loop: request_enable(), then cycles of cycle_period_us
  // (sleeping on the clock) until the machine reports enabled (true) or a fault (false, error() = its text).
  bool enable_blocking();
  // Lifecycle: request_disable(false) if not yet disabling, then cycles (RPDO + SYNC) until the drive reports
  // a disabled state or 2 x disable_timeout_ms pass; for exit paths that will not call end_cycle() again. NMT
  // stays operational. False (error() set) when the drive did not confirm.
  bool disable_blocking();

  // Worst-case bus load of one cycle of the frames in use (RPDO1, SYNC, 3 TPDOs, heartbeats' share) at the
  // configured bitrate and `period_s`.
  [[nodiscard]] BusLoad bus_load(double period_s = 0.001) const;

  // The 9 COB-IDs the rig receives (SDO answers, heartbeats, EMCY of both nodes; the three TPDOs): for the
  // kernel receive filters of SocketCanBus::set_filters().
  static constexpr std::size_t kReceiveIdCount = 9;
  [[nodiscard]] std::array<std::uint32_t, kReceiveIdCount> receive_ids() const;

  // Diagnostics.
  [[nodiscard]] const CanRigCounters& counters() const { return counters_; }
  [[nodiscard]] std::uint16_t statusword() const { return statusword_; }
  [[nodiscard]] Cia402State drive_state() const { return decode_statusword(statusword_); }
  [[nodiscard]] std::uint16_t controlword() const { return controlword_; }
  [[nodiscard]] std::int32_t target_velocity_units() const { return target_units_; }
  [[nodiscard]] Cia402Mode drive_mode() const { return mode_; }
  [[nodiscard]] const EmcyMessage& last_emcy() const { return last_emcy_; }
  [[nodiscard]] const CanRigConfig& config() const { return cfg_; }
  // Conversions (exposed for tests and tools); the drive's are DriveScaling's, the command's clamped to rated
  // torque, the sensor node's SteerTorqueScaling's.
  [[nodiscard]] std::int32_t velocity_units_from_radps(double radps) const;
  [[nodiscard]] std::int32_t torque_units_from_Nm(double torque_Nm) const;
  [[nodiscard]] double radps_from_velocity_units(std::int64_t units) const;
  [[nodiscard]] double rad_from_position_counts(std::int64_t counts) const;
  [[nodiscard]] double torque_Nm_from_units(std::int64_t units) const;
  [[nodiscard]] double steer_torque_Nm_from_counts(std::int64_t counts) const;

  static PdoMapping drive_rpdo1_mapping(bool torque_mode);
  bool choose_drive_mode();  // 0x6502 / drive_mode / the haptic law -> mode_ (start(); false with error set)
  static PdoMapping drive_tpdo1_mapping();
  static PdoMapping drive_tpdo2_mapping();
  PdoMapping sensor_tpdo1_mapping() const;

 private:
  void on_frame(const CanFrame& f, std::uint64_t now_ns) override;  // FrameListener (also used by read())
  void on_heartbeat(HeartbeatConsumer& hb);
  void on_emcy(const CanFrame& f);
  void drain(std::uint64_t now_ns);
  void latch_fault(const hal::RigFault& fault);  // RT-safe: the first fault wins, then stop and disable
  void check_cycle(std::uint64_t now_ns,
                   std::uint32_t& health);  // heartbeats, bus errors, stale PDOs, statusword
  void step_enable();
  void step_disable();
  [[nodiscard]] std::uint32_t cycles_for_ms(std::uint32_t ms) const;
  hal::RigMeasurement measurement(std::uint64_t now_ns, std::uint32_t health);
  void send_cycle_frames(std::uint64_t now_ns);
  bool run_cycle_blocking();  // one boot-time cycle: send RPDO + SYNC, sleep one period, drain
  bool fail(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  bool sdo_write(SdoClient& c, std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::size_t size);
  // False with `missing` set (and no error) when the object does not exist; false with error_ set on other
  // failures.
  bool sdo_read(SdoClient& c, std::uint16_t index, std::uint8_t sub, std::uint32_t& value, bool& missing);
  bool configure_pdo(SdoClient& c, bool tpdo, int number, std::uint8_t node, const PdoMapping& m);
  bool wait_boot_up(std::uint8_t node, std::uint64_t deadline_ns);
  // The steps of start(), in order; each returns false with error_ set.
  void reset_cycle_state();
  bool reset_nodes();
  bool configure_drive();
  bool configure_sensor();
  bool start_nodes();
  bool wait_first_pdos();
  void set_disabling();

  CanBus& bus_;
  Clock& clock_;
  CanRigConfig cfg_;
  DriveScaling scaling_;
  SteerTorqueScaling torque_scaling_;  // the sensor node's counts
  SdoClient drive_sdo_;
  SdoClient sensor_sdo_;
  HeartbeatProducer hb_producer_;
  HeartbeatConsumer drive_hb_;
  HeartbeatConsumer sensor_hb_;
  PdoMapping rpdo1_, dtpdo1_, dtpdo2_, stpdo1_;
  // Rear-wheel speed: the firmware's end-fit FOAW estimator (rig-facts.md), shared with hal/sim.
  core::FoawEstimator speed_;
  core::MovingAverage speed_average_;  // after the FOAW (speed_average_samples; 1 = none)
  double speed_mps_ = 0.0;
  std::uint64_t last_speed_sample_ns_ = 0;

  hal::RigStatus status_ = hal::RigStatus::kDisabled;
  hal::RigFault fault_{};
  std::string error_;        // lifecycle only (start, enable_blocking, disable_blocking)
  std::uint64_t period_ns_;  // the loop's period (end_cycle), cycle_period_us until the first end_cycle
  Cia402State enable_last_state_ = Cia402State::kNotReadyToSwitchOn;
  std::uint32_t enable_step_cycles_ = 0;  // cycles in the current CiA 402 state while enabling
  std::uint32_t disable_cycles_ = 0;      // cycles since the quick stop began
  Cia402Mode mode_ = Cia402Mode::kCyclicSyncVelocity;
  bool started_ = false;    // start() succeeded: NMT operational, cyclic frames allowed
  bool running_ = false;    // cyclic fault monitoring active (after start)
  bool disabling_ = false;  // quick stop then disable voltage in progress

  std::uint16_t statusword_ = 0;
  std::uint16_t controlword_ = cw::kDisableVoltage;
  std::int32_t target_units_ = 0;
  std::int64_t position_counts_ = 0, velocity_units_ = 0, torque_units_ = 0;
  std::int64_t torque_counts_ = 0, wheel_counts_ = 0;
  bool fresh_d1_ = false, fresh_d2_ = false, fresh_s1_ = false;
  std::uint32_t stale_run_ = 0;
  std::uint32_t pending_health_ = 0;  // latched between read()s (tx overflow, EMCY, bus error)
  std::uint32_t fault_code_ = 0;
  EmcyMessage last_emcy_{};
  BusErrorCounters last_bus_errors_{};
  CanRigCounters counters_{};
};

}  // namespace bikesim::can
