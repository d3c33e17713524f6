// CanRig's lifecycle calls (supervisor thread; they block up to the configured timeouts): boot (NMT, SDO
// configuration, first PDOs), and the blocking drivers of the per-cycle enable/disable machine for tools and
// exit paths.
#include <cmath>
#include <cstdarg>

#include "bikesim/can/can_rig.hpp"
#include "bikesim/can/sdo_abort.hpp"
#include "bikesim/config/rig_checks.hpp"
#include "printf_text.hpp"

namespace bikesim::can {
namespace {
constexpr std::uint64_t kMs = 1'000'000;

// The factors CanRig scales, clamps and estimates the speed with, each > 0. The schema's ranges ensure it for
// every config the loader reads (config::check_can_rig checks only relations); it is checked again here
// because a CanRigConfig built in code that got one wrong would not just be off: a 0, negative or non-finite
// factor saturates or flips the drive's command (torque_units_from_Nm divides by rated_torque_Nm), lets the
// max_steer_rate_radps clamp pass every rate, or makes the measurements non-finite. Returns the first bad
// key, nullptr when all are fine.
const char* bad_scale_factor(const CanRigConfig& c, double& value) {
  const struct {
    const char* key;
    double v;
  } factors[] = {{"steer_encoder_counts_per_rev", c.steer_encoder_counts_per_rev},
                 {"velocity_units_per_count_per_s", c.velocity_units_per_count_per_s},
                 {"rated_torque_Nm", c.rated_torque_Nm},
                 {"torque_actual_units_per_rated", c.torque_actual_units_per_rated},
                 {"max_steer_rate_radps", c.max_steer_rate_radps},
                 {"rear_wheel_counts_per_rev", c.rear_wheel_counts_per_rev},
                 {"rear_wheel_radius_m", c.rear_wheel_radius_m},
                 {"speed_foaw_error_counts", c.speed_foaw_error_counts}};
  for (const auto& f : factors) {
    value = f.v;
    if (!(std::isfinite(f.v) && f.v > 0.0)) return f.key;
  }
  return nullptr;
}
}  // namespace

bool CanRig::fail(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  error_ = detail::vprintf_text(fmt, ap);
  va_end(ap);
  return false;
}

bool CanRig::run_cycle_blocking() {
  if (disabling_) step_disable();
  send_cycle_frames(clock_.now_ns());
  clock_.sleep_for_ns(std::uint64_t{cfg_.cycle_period_us} * 1000);
  drain(clock_.now_ns());
  return true;
}

bool CanRig::sdo_write(SdoClient& c, std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                       std::size_t size) {
  SdoBlockingOptions opt;
  opt.timeout_ns = std::uint64_t{cfg_.sdo_timeout_ms} * kMs;
  opt.other = this;
  const SdoStatus st = sdo_write_blocking(c, bus_, clock_, index, sub, value, size, opt);
  if (st == SdoStatus::kDone) return true;
  const char* who = c.node_id() == cfg_.drive_node_id ? "drive" : "sensor";
  if (st == SdoStatus::kAborted || st == SdoStatus::kTimedOut) {
    return fail("start: SDO write 0x%04X:%02X = 0x%X to %s node %u %s: 0x%08X %s", index, sub, value, who,
                c.node_id(), st == SdoStatus::kAborted ? "aborted" : "timed out", c.abort_code(),
                sdo_abort_name(c.abort_code()));
  }
  return fail("start: SDO write 0x%04X:%02X to %s node %u failed: %s", index, sub, who, c.node_id(),
              sdo_status_name(st));
}

bool CanRig::sdo_read(SdoClient& c, std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                      bool& missing) {
  SdoBlockingOptions opt;
  opt.timeout_ns = std::uint64_t{cfg_.sdo_timeout_ms} * kMs;
  opt.other = this;
  missing = false;
  const SdoStatus st = sdo_upload_blocking(c, bus_, clock_, index, sub, opt);
  if (st == SdoStatus::kDone) {
    value = c.value_u32();
    return true;
  }
  if (st == SdoStatus::kAborted &&
      (c.abort_code() == kSdoAbortNoObject || c.abort_code() == kSdoAbortNoSubIndex)) {
    missing = true;
    return false;  // no error: both callers (0x6502, 0x6061) have a fallback for an object the drive lacks
  }
  const char* who = c.node_id() == cfg_.drive_node_id ? "drive" : "sensor";
  if (st == SdoStatus::kAborted || st == SdoStatus::kTimedOut) {
    return fail("start: SDO read 0x%04X:%02X from %s node %u %s: 0x%08X %s", index, sub, who, c.node_id(),
                st == SdoStatus::kAborted ? "aborted" : "timed out", c.abort_code(),
                sdo_abort_name(c.abort_code()));
  }
  return fail("start: SDO read 0x%04X:%02X from %s node %u failed: %s", index, sub, who, c.node_id(),
              sdo_status_name(st));
}

// CiA 301 7.4.8: disable the PDO (COB-ID bit 31), set the transmission type, clear the mapping count, write
// the entries, set the count, enable the PDO.
bool CanRig::configure_pdo(SdoClient& c, bool tpdo, int number, std::uint8_t node, const PdoMapping& m) {
  const auto comm = static_cast<std::uint16_t>((tpdo ? 0x1800 : 0x1400) + number - 1);
  const auto map = static_cast<std::uint16_t>((tpdo ? 0x1A00 : 0x1600) + number - 1);
  const std::uint32_t cob = tpdo ? tpdo_cob(number, node) : rpdo_cob(number, node);
  if (!sdo_write(c, comm, 1, 0x80000000u | cob, 4)) return false;
  if (!sdo_write(c, comm, 2, 1, 1)) return false;  // transmission type 1: synchronous, every SYNC
  if (!sdo_write(c, map, 0, 0, 1)) return false;
  for (std::uint8_t i = 0; i < m.count; ++i) {
    if (!sdo_write(c, map, static_cast<std::uint8_t>(i + 1), m.entries[i].mapping_value(), 4)) return false;
  }
  if (!sdo_write(c, map, 0, m.count, 1)) return false;
  return sdo_write(c, comm, 1, cob, 4);
}

bool CanRig::wait_boot_up(std::uint8_t node, std::uint64_t deadline_ns) {
  HeartbeatConsumer& hb = node == cfg_.drive_node_id ? drive_hb_ : sensor_hb_;
  while (hb.state() != NmtState::kBootUp && hb.state() != NmtState::kPreOperational) {
    if (clock_.now_ns() > deadline_ns) {
      return fail("start: no boot-up message from %s node %u within %u ms after NMT reset communication",
                  node == cfg_.drive_node_id ? "drive" : "sensor", node, cfg_.boot_timeout_ms);
    }
    clock_.sleep_for_ns(100'000);
    drain(clock_.now_ns());
  }
  return true;
}

bool CanRig::choose_drive_mode() {
  // The haptic law fixes the family: velocity (CSV 9, PV 3) or torque (CST 10, profile torque 4). "auto"
  // prefers the cyclic synchronous mode when 0x6502 lists it or is absent (the 0x6060 write then tells).
  const bool torque = cfg_.torque_mode;
  const Cia402Mode cyclic = torque ? Cia402Mode::kCyclicSyncTorque : Cia402Mode::kCyclicSyncVelocity;
  const Cia402Mode profile = torque ? Cia402Mode::kProfileTorque : Cia402Mode::kProfileVelocity;
  using M = CanRigConfig::DriveMode;
  if (cfg_.drive_mode != M::kAuto) {
    const bool want_cyclic = cfg_.drive_mode == M::kCsv || cfg_.drive_mode == M::kCst;
    mode_ = want_cyclic ? cyclic : profile;
    return true;
  }
  std::uint32_t modes = 0;
  bool missing = false;
  if (sdo_read(drive_sdo_, od402::kSupportedDriveModes, 0, modes, missing)) {
    const std::uint32_t cyclic_bit = torque ? kSupportsCst : kSupportsCsv;
    const std::uint32_t profile_bit = torque ? kSupportsTq : kSupportsPv;
    if (!(modes & (cyclic_bit | profile_bit))) {
      return fail("start: drive node %u supports neither %s (0x6502 supported drive modes = 0x%08X)%s",
                  cfg_.drive_node_id, torque ? "CST nor profile torque" : "CSV nor PV", modes,
                  torque ? "; haptic_law = kinematic-torque needs a torque mode" : "");
    }
    mode_ = (modes & cyclic_bit) ? cyclic : profile;
    return true;
  }
  if (!missing) return false;
  mode_ = cyclic;  // no 0x6502: assume the cyclic mode, the 0x6060 write tells
  return true;
}

bool CanRig::start() {
  started_ = running_ = false;
  error_.clear();
  try {
    config::check_can_rig(cfg_);
  } catch (const config::ConfigError& e) {
    return fail("start: invalid configuration: %s", e.what());
  }
  double value = 0.0;
  if (const char* key = bad_scale_factor(cfg_, value))
    return fail("start: invalid configuration: can.%s = %g: allowed a finite value > 0", key, value);
  reset_cycle_state();
  if (!reset_nodes() || !configure_drive() || !configure_sensor() || !start_nodes() || !wait_first_pdos()) {
    started_ = false;
    return false;
  }
  running_ = true;
  last_bus_errors_ = bus_.errors();
  stale_run_ = 0;
  return true;
}

// Forget the last run: no fault, no target, no speed history, the drive commanded to disable voltage.
void CanRig::reset_cycle_state() {
  status_ = hal::RigStatus::kDisabled;
  fault_ = {};
  disabling_ = false;
  controlword_ = cw::kDisableVoltage;
  target_units_ = 0;
  fault_code_ = 0;
  stale_run_ = 0;
  statusword_ = 0;
  speed_.reset();
  speed_average_.reset();
  speed_mps_ = 0.0;
  last_speed_sample_ns_ = 0;
}

// NMT reset communication of both nodes, then their boot-up messages within boot_timeout_ms.
bool CanRig::reset_nodes() {
  drain(clock_.now_ns());  // forget whatever was queued
  // Our heartbeat starts at once (pre-operational), so the drive's consumer sees it from its first enable.
  hb_producer_.set_state(NmtState::kPreOperational);
  // Fresh consumers (after the drain): the boot-up after the reset is what we wait for, not an older state.
  drive_hb_ = HeartbeatConsumer(cfg_.drive_node_id, std::uint64_t{cfg_.node_heartbeat_timeout_ms} * kMs);
  sensor_hb_ = HeartbeatConsumer(cfg_.sensor_node_id, std::uint64_t{cfg_.node_heartbeat_timeout_ms} * kMs);
  for (std::uint8_t node : {cfg_.drive_node_id, cfg_.sensor_node_id}) {
    if (bus_.send(make_nmt_frame(NmtCommand::kResetCommunication, node)) != SendResult::kSent) {
      return fail("start: could not send NMT reset communication to node %u (tx queue full or bus error)",
                  node);
    }
  }
  hb_producer_.poll(clock_.now_ns(), bus_);
  const std::uint64_t deadline = clock_.now_ns() + std::uint64_t{cfg_.boot_timeout_ms} * kMs;
  return wait_boot_up(cfg_.drive_node_id, deadline) && wait_boot_up(cfg_.sensor_node_id, deadline);
}

// The drive's mode of operation (docs/design.md §6), its heartbeats (it produces its own and consumes ours: a
// dead daemon stops the motor) and its three PDOs.
bool CanRig::configure_drive() {
  if (!choose_drive_mode()) return false;
  if (!sdo_write(drive_sdo_, od402::kModesOfOperation, 0, static_cast<std::uint8_t>(mode_), 1)) return false;
  std::uint32_t display = 0;
  bool missing = false;
  if (sdo_read(drive_sdo_, od402::kModesOfOperationDisplay, 0, display, missing)) {
    if (static_cast<std::int8_t>(display & 0xFF) != static_cast<std::int8_t>(mode_)) {
      return fail("start: drive node %u shows mode %d in 0x6061 after 0x6060 = %d was written",
                  cfg_.drive_node_id, static_cast<std::int8_t>(display & 0xFF), static_cast<int>(mode_));
    }
  } else if (!missing) {
    return false;
  }
  if (!sdo_write(drive_sdo_, 0x1017, 0, cfg_.node_heartbeat_period_ms, 2)) return false;
  if (!sdo_write(
          drive_sdo_, 0x1016, 1,
          (std::uint32_t{cfg_.master_node_id} << 16) | (cfg_.drive_heartbeat_consumer_timeout_ms & 0xFFFF),
          4)) {
    return false;
  }
  return configure_pdo(drive_sdo_, false, 1, cfg_.drive_node_id, rpdo1_) &&
         configure_pdo(drive_sdo_, true, 1, cfg_.drive_node_id, dtpdo1_) &&
         configure_pdo(drive_sdo_, true, 2, cfg_.drive_node_id, dtpdo2_);
}

// The sensor node's heartbeat and (unless it comes pre-configured) its TPDO1.
bool CanRig::configure_sensor() {
  if (!sdo_write(sensor_sdo_, 0x1017, 0, cfg_.node_heartbeat_period_ms, 2)) return false;
  return !cfg_.configure_sensor_pdo || configure_pdo(sensor_sdo_, true, 1, cfg_.sensor_node_id, stpdo1_);
}

// NMT start of both nodes; from here the cyclic frames are allowed and the nodes' heartbeats watched.
bool CanRig::start_nodes() {
  for (std::uint8_t node : {cfg_.drive_node_id, cfg_.sensor_node_id}) {
    if (bus_.send(make_nmt_frame(NmtCommand::kStart, node)) != SendResult::kSent) {
      return fail("start: could not send NMT start to node %u", node);
    }
  }
  hb_producer_.set_state(NmtState::kOperational);
  started_ = true;
  const std::uint64_t now = clock_.now_ns();
  drive_hb_.arm(now);
  sensor_hb_.arm(now);
  return true;
}

// The first PDOs of both nodes within boot_timeout_ms prove the mappings work end to end.
bool CanRig::wait_first_pdos() {
  const std::uint64_t pdo_deadline = clock_.now_ns() + std::uint64_t{cfg_.boot_timeout_ms} * kMs;
  bool have_d1 = false, have_d2 = false, have_s1 = false;
  while (!(have_d1 && have_d2 && have_s1)) {
    if (clock_.now_ns() > pdo_deadline) {
      return fail("start: no %s%s%swithin %u ms after NMT start", have_d1 ? "" : "TPDO1 from the drive, ",
                  have_d2 ? "" : "TPDO2 from the drive, ", have_s1 ? "" : "TPDO1 from the sensor node ",
                  cfg_.boot_timeout_ms);
    }
    run_cycle_blocking();
    have_d1 |= fresh_d1_;
    have_d2 |= fresh_d2_;
    have_s1 |= fresh_s1_;
  }
  return true;
}

bool CanRig::enable_blocking() {
  request_enable();
  while (status_ == hal::RigStatus::kEnabling) {
    (void)read();  // steps the machine with the statusword answered to the last SYNC
    if (status_ != hal::RigStatus::kEnabling) break;
    end_cycle(period_ns_);
    clock_.sleep_for_ns(period_ns_);
  }
  if (status_ == hal::RigStatus::kEnabled) return true;
  error_ = "enable: " + describe(fault_);
  return false;
}

bool CanRig::disable_blocking() {
  if (!started_) return true;
  if (!disabling_) request_disable(false);
  const std::uint64_t deadline = clock_.now_ns() + 2 * std::uint64_t{cfg_.disable_timeout_ms} * kMs;
  while (clock_.now_ns() < deadline) {
    run_cycle_blocking();
    if (controlword_ == cw::kDisableVoltage && !cia402_powered(drive_state())) {
      if (status_ == hal::RigStatus::kDisabling) status_ = hal::RigStatus::kDisabled;
      return true;
    }
  }
  char sw[64];
  return fail("disable: drive node %u did not confirm the disable within %u ms (%s)", cfg_.drive_node_id,
              2 * cfg_.disable_timeout_ms, describe_statusword(statusword_, sw, sizeof sw));
}

}  // namespace bikesim::can
