#pragma once
// The boundary between the 1 kHz loop and the physical (or emulated, or simulated) rig.
// Every call is made from the RT thread: no allocation, no blocking beyond the backend's configured budget,
// no exceptions.
#include <cstdint>

namespace bikesim::hal {

// Health flags of a measurement (bit set = problem). Part of the ring ABI (CycleRecord::rig_health).
enum RigHealth : std::uint32_t {
  kHealthOk = 0,
  kSteerAngleStale = 1u << 0,    // no fresh steer encoder value this cycle
  kSteerTorqueStale = 1u << 1,   // no fresh torque-sensor value this cycle
  kSpeedStale = 1u << 2,         // no fresh rear-wheel value this cycle
  kDriveFault = 1u << 3,         // the drive reports a fault (CiA 402 statusword / EMCY)
  kDriveNotEnabled = 1u << 4,    // the drive is not in "operation enabled"
  kBusError = 1u << 5,           // CAN error passive / bus-off / controller problem
  kTxOverflow = 1u << 6,         // a command could not be queued (counted, not waited on)
  kNodeLost = 1u << 7,           // a heartbeat of a node timed out
  kSensorOutOfRange = 1u << 8,   // a value outside the sensor's range (e.g. torque saturation)
};

struct RigMeasurement {
  double steer_torque_Nm = 0.0;     // T_S,pi: torque-sensor reading
  double steer_angle_rad = 0.0;     // delta_pi: steer encoder
  double steer_rate_radps = 0.0;    // the drive's velocity actual, where available
  double speed_mps = 0.0;           // v_pi: from the rear-wheel encoder
  double rear_wheel_angle_rad = 0.0;
  double motor_torque_Nm = 0.0;     // the drive's torque actual, where available
  std::uint64_t sample_time_ns = 0; // CLOCK_MONOTONIC (or virtual) time the values refer to
  std::uint32_t health = kHealthOk; // RigHealth bits
  std::uint32_t fault_code = 0;     // backend-specific detail (e.g. CiA 301 EMCY error code)
};

enum class RigStatus : std::uint8_t { kDisabled, kEnabling, kEnabled, kFault };

class Rig {
 public:
  virtual ~Rig() = default;

  // Brings the rig to "ready, drive disabled" (boot, configuration). Not RT: may block up to its timeouts.
  // Returns false with `error()` set on failure.
  virtual bool start() = 0;
  // Enables the drive (CiA 402 enable operation). Not RT.
  virtual bool enable() = 0;
  // Stops the motor (zero velocity / quick stop) and disables the drive. Safe to call in any state, repeatedly,
  // from any exit path, and from the RT thread.
  virtual void disable() = 0;
  // The loop declares a fault: stop the motor, disable the drive, keep reporting measurements.
  virtual void fault() = 0;

  // RT: the newest measurements (the values answered to the previous cycle's SYNC on CAN).
  virtual RigMeasurement read() = 0;
  // RT: the steer-rate command for this cycle [rad/s]. Ignored unless enabled (and in a velocity mode).
  virtual void command(double steer_rate_radps) = 0;
  // RT: the motor-torque command for this cycle [N m] (haptic_law = kinematic-torque). Ignored unless enabled and
  // in a torque mode; a backend without a torque mode ignores it (torque_mode() = false).
  virtual void command_torque(double /*motor_torque_Nm*/) {}
  // Whether the drive was configured in a torque mode (CiA 402 mode 10 or 4). Fixed for the rig's life: the haptic
  // law, and with it the mode, changes only with a restart.
  [[nodiscard]] virtual bool torque_mode() const { return false; }
  // RT: called once per cycle after command(); backends that are driven by time (the simulation) advance here,
  // CAN sends RPDO + SYNC here. `period_ns` is the loop period.
  virtual void end_cycle(std::uint64_t period_ns) = 0;

  // What the rider sees of the virtual bicycle (on the real rig: the visualization; the simulated riders of
  // hal/sim use it to steer). Called by the loop once per cycle after computing the new state. Default: nothing.
  struct VirtualView {
    double roll_rad = 0.0, roll_rate_radps = 0.0, steer_rad = 0.0, steer_rate_radps = 0.0, yaw_rad = 0.0,
           speed_mps = 0.0;
  };
  virtual void present(const VirtualView& /*view*/) {}

  [[nodiscard]] virtual RigStatus status() const = 0;
  // Human-readable reason of the last start()/enable() failure or fault; valid until the next call.
  [[nodiscard]] virtual const char* error() const = 0;
};

}  // namespace bikesim::hal
