#pragma once
// The boundary between the 1 kHz loop and the physical (or emulated, or simulated) rig (docs/design.md §11).
// Two kinds of calls, by construction:
//  - lifecycle calls (start, stop, error, describe): may block up to their configured timeouts and may
//  allocate;
//    made only from the supervisor thread, never while the RT loop runs the cycle calls;
//  - cycle calls (read, command, command_torque, end_cycle, request_enable, request_disable, present, status,
//    fault): made once per cycle from the RT thread; they never block, allocate, throw or format text.
//    Enabling and disabling the drive are requests that a per-cycle state machine carries out (timeouts
//    counted in cycles); a fault latches as a RigFault (an enum and numbers) whose text describe() makes
//    later, off the RT thread.
#include <cstdint>
#include <string>

namespace bikesim::hal {

// Health flags of a measurement (bit set = problem). Part of the ring ABI (CycleRecord::rig_health).
enum RigHealth : std::uint32_t {
  kHealthOk = 0,
  kSteerAngleStale = 1u << 0,   // no fresh steer encoder value this cycle
  kSteerTorqueStale = 1u << 1,  // no fresh torque-sensor value this cycle
  kSpeedStale = 1u << 2,        // no fresh rear-wheel value this cycle
  kDriveFault = 1u << 3,        // the drive reports a fault (CiA 402 statusword / EMCY)
  kDriveNotEnabled = 1u << 4,   // the drive is not in "operation enabled"
  kBusError = 1u << 5,          // CAN error passive / bus-off / controller problem
  kTxOverflow = 1u << 6,        // a command could not be queued (counted, not waited on)
  kNodeLost = 1u << 7,          // a heartbeat of a node timed out
  kSensorOutOfRange = 1u << 8,  // a value outside the sensor's range (e.g. torque saturation)
};

struct RigMeasurement {
  double steer_torque_Nm = 0.0;   // T_S,pi: torque-sensor reading
  double steer_angle_rad = 0.0;   // delta_pi: steer encoder
  double steer_rate_radps = 0.0;  // the drive's velocity actual, where available
  double speed_mps = 0.0;         // v_pi: from the rear-wheel encoder
  double rear_wheel_angle_rad = 0.0;
  double motor_torque_Nm = 0.0;      // the drive's torque actual, where available
  std::uint64_t sample_time_ns = 0;  // CLOCK_MONOTONIC (or virtual) time the values refer to
  std::uint32_t health = kHealthOk;  // RigHealth bits
  std::uint32_t fault_code = 0;      // backend-specific detail (e.g. CiA 301 EMCY error code)
};

// kEnabling / kDisabling: a request is being carried out by the per-cycle state machine.
enum class RigStatus : std::uint8_t { kDisabled, kEnabling, kEnabled, kDisabling, kFault };

// Why the rig latched a fault: a kind and up to three numbers whose meaning the kind gives (see each
// backend's describe()). Trivially copyable, so the loop can hand it to other threads through atomics or the
// ring.
enum class RigFaultKind : std::uint8_t {
  kNone = 0,
  kNotStarted = 1,     // request_enable() before a successful start()
  kEnableTimeout = 2,  // a = node, b = CiA 402 state (Cia402State), c = statusword << 16 | controlword sent
  kHeartbeatLost = 3,  // a = node
  kNodeRebooted = 4,   // a = node
  kNodeLeftOperational = 5,  // a = node, b = NMT state it reports
  kEmcy = 6,                 // a = node, b = EMCY error code, c = error register
  kStalePdo = 7,  // a = consecutive cycles, b = missing bits (1 drive TPDO1, 2 drive TPDO2, 4 sensor TPDO1)
  kDriveReportsFault = 8,  // a = node, b = statusword
  kDriveLeftEnabled = 9,   // a = node, b = statusword
  kBusOff = 10,
  kInjectedDriveFault = 11,  // a = fault code (virtual rig test hook)
  kInjectedEnableFailure = 12,
};

struct RigFault {
  RigFaultKind kind = RigFaultKind::kNone;
  std::uint32_t a = 0, b = 0, c = 0;
  friend bool operator==(const RigFault&, const RigFault&) = default;
};

class Rig {
 public:
  virtual ~Rig() = default;

  // ---- lifecycle (supervisor thread only; may block) ----
  // Brings the rig to "ready, drive disabled" (boot, configuration); the drive is then enabled by
  // request_enable() from the loop. Returns false with error() set on failure.
  virtual bool start() = 0;
  // Stops the motor (zero velocity / quick stop) and disables the drive, waiting up to the backend's timeout
  // for the drive to confirm. Safe in any state, repeatedly, from every exit path (also after a failed
  // start).
  virtual void stop() = 0;
  // Text of the last start()/stop() failure.
  [[nodiscard]] virtual std::string error() const = 0;
  // Text of a fault latched by the cycle calls (names the node, state, codes). A pure function of `fault` and
  // the configuration: safe to call from any thread.
  [[nodiscard]] virtual std::string describe(const RigFault& fault) const = 0;

  // ---- cycle calls (RT thread; never block, allocate, throw or format text) ----
  // The newest measurements (the values answered to the previous cycle's SYNC on CAN). Steps the
  // enable/disable state machine with what the drive answered.
  virtual RigMeasurement read() = 0;
  // The steer-rate command for this cycle [rad/s]. Ignored unless enabled (and in a velocity mode).
  virtual void command(double steer_rate_radps) = 0;
  // The motor-torque command for this cycle [N m] (haptic_law = kinematic-torque). Ignored unless enabled and
  // in a torque mode; a backend without a torque mode ignores it (torque_mode() = false).
  virtual void command_torque(double /*motor_torque_Nm*/) {}
  // Whether the drive was configured in a torque mode (CiA 402 mode 10 or 4). Fixed for the rig's life: the
  // haptic law, and with it the mode, changes only with a restart. A cycle call like the others (a stored
  // flag).
  [[nodiscard]] virtual bool torque_mode() const { return false; }
  // Called once per cycle after command(); backends that are driven by time (the simulation) advance here,
  // CAN sends RPDO + SYNC here. `period_ns` is the loop period.
  virtual void end_cycle(std::uint64_t period_ns) = 0;
  // Starts enabling the drive (CiA 402: fault reset if needed, shutdown, switch on, enable operation), one
  // step per cycle; status() is kEnabling until it is kEnabled, or kFault (with fault()) when a step times
  // out. Clears a latched fault (the fault reset). Ignored while kEnabled or kEnabling.
  virtual void request_enable() = 0;
  // Stops the motor (quick stop, zero velocity) and disables the drive over the next cycles. `fault` = true:
  // the loop declared a fault (status() becomes kFault and stays so until request_enable()).
  virtual void request_disable(bool fault) = 0;

  // What the rider sees of the virtual bicycle (on the real rig: the visualization; the simulated riders of
  // hal/sim use it to steer). Called by the loop once per cycle after computing the new state. Default:
  // nothing.
  struct VirtualView {
    double roll_rad = 0.0, roll_rate_radps = 0.0, steer_rad = 0.0, steer_rate_radps = 0.0, yaw_rad = 0.0,
           speed_mps = 0.0;
  };
  virtual void present(const VirtualView& /*view*/) {}

  [[nodiscard]] virtual RigStatus status() const = 0;
  // The latched fault (kind kNone unless status() is kFault because of the rig itself; a loop-declared fault
  // is kNone here: the loop knows its own reason).
  [[nodiscard]] virtual RigFault fault() const = 0;
};

}  // namespace bikesim::hal
