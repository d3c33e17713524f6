// The schema of [rig.can] (the plain struct of bikesim/config/can_rig_config.hpp).
#include "bikesim/config/choice_names.hpp"
#include "bikesim/core/units.hpp"
#include "schema_builders.hpp"
#include "schema_tables.hpp"

namespace bikesim::config::schema_detail {

using core::kRadPerDeg;

namespace {
constexpr Key kBusKeys[] = {
    string<&Config::can_rig, &CanRigConfig::interface>(
        "interface",
        R"doc(The interface the daemon opens. Use `vcan0` for the emulator. Bring it up first: `ip link set can0 up type can bitrate 1000000`. An interface that does not exist is reported at start-up (exit 1).)doc",
        {.allowed = R"(a SocketCAN interface name of 1..15 characters)"}),
    integer<&Config::can_rig, &CanRigConfig::bitrate_bps>(
        "bitrate_bps", "bit/s", 10000, 1000000,
        R"doc(Used only for the bus-load figure in `bikesimctl status`. The interface's real bitrate is set by `ip link`, so keep the two equal.)doc"),
    integer<&Config::can_rig, &CanRigConfig::cycle_period_us>(
        "cycle_period_us", "µs", 100, 100000,
        R"doc(The RPDO + SYNC period during `start()`/`enable()`, before the RT loop runs. After that the loop's own period (`loop.rate_hz`) applies. Keep it equal to 1e6/`loop.rate_hz`.)doc"),
    integer<&Config::can_rig, &CanRigConfig::master_node_id>(
        "master_node_id", "", 1, 127, R"doc(The daemon's node id. Its heartbeat COB-ID is 0x700 + id.)doc",
        {.allowed = R"(distinct)"}),
    integer<&Config::can_rig, &CanRigConfig::drive_node_id>(
        "drive_node_id", "", 1, 127,
        R"doc(The drive's node id (docs/design.md §6). Set it to what the drive is configured to.)doc",
        {.allowed = R"(distinct)"}),
    integer<&Config::can_rig, &CanRigConfig::sensor_node_id>(
        "sensor_node_id", "", 1, 127, R"doc(The sensor node's id.)doc", {.allowed = R"(distinct)"}),
};

constexpr Key kTimingKeys[] = {
    integer<&Config::can_rig, &CanRigConfig::master_heartbeat_period_ms>(
        "master_heartbeat_period_ms", "ms", 1, 65535, R"doc(The daemon's heartbeat period.)doc"),
    integer<&Config::can_rig, &CanRigConfig::drive_heartbeat_consumer_timeout_ms>(
        "drive_heartbeat_consumer_timeout_ms", "ms", 1, 65535,
        R"doc(Written to the drive's 0x1016:01. **The drive stops the motor on its own** if the daemon's heartbeat is missing this long, for example when the daemon dies (docs/design.md §5). Lower it for a faster stop. It must stay well above the heartbeat period plus scheduling jitter.)doc",
        {.allowed = R"(> `master_heartbeat_period_ms`)"}),
    integer<&Config::can_rig, &CanRigConfig::node_heartbeat_period_ms>(
        "node_heartbeat_period_ms", "ms", 1, 65535,
        R"doc(Written to 0x1017 of both nodes: their heartbeat period.)doc"),
    integer<&Config::can_rig, &CanRigConfig::node_heartbeat_timeout_ms>(
        "node_heartbeat_timeout_ms", "ms", 1, 65535,
        R"doc(The daemon's consumer of the nodes' heartbeats. A node silent this long counts as lost (FAULT).)doc",
        {.allowed = R"(> `node_heartbeat_period_ms`)"}),
    integer<&Config::can_rig, &CanRigConfig::sdo_timeout_ms>(
        "sdo_timeout_ms", "ms", 1, 10000,
        R"doc(Wait for each SDO response during configuration. Every abort is logged with its code.)doc"),
    integer<&Config::can_rig, &CanRigConfig::boot_timeout_ms>(
        "boot_timeout_ms", "ms", 10, 60000,
        R"doc(Wait for the nodes' boot-up after NMT reset-communication, and for the first PDOs after NMT start. Raise it for drives that boot slowly.)doc"),
    integer<&Config::can_rig, &CanRigConfig::state_transition_timeout_ms>(
        "state_transition_timeout_ms", "ms", 1, 10000,
        R"doc(Wait for each CiA 402 transition of enable (controlword 0x06 → 0x07 → 0x0F). A timeout reports the decoded statusword.)doc"),
    integer<&Config::can_rig, &CanRigConfig::disable_timeout_ms>(
        "disable_timeout_ms", "ms", 1, 10000,
        R"doc(After a quick stop, the drive is disabled (disable voltage) after this long at the latest.)doc"),
    integer<&Config::can_rig, &CanRigConfig::stale_cycles_to_fault>(
        "stale_cycles_to_fault", "cycles", 1, 10000,
        R"doc(The backend reports a fault after this many consecutive cycles without fresh drive or sensor PDOs. It is separate from `safety.stale_cycles_max`, which acts on the stale flags, and whichever is smaller acts first.)doc"),
};

constexpr Key kDriveKeys[] = {
    choice<&Config::can_rig, &CanRigConfig::drive_mode>(
        "drive_mode", kDriveModeNames,
        R"doc(The haptic law picks the family. Velocity laws (eq3, torque-ratio, zero-input): `"auto"` = cyclic synchronous velocity (0x6060 = 9) if 0x6502 lists it or 0x6502 is absent, else profile velocity (3); `"csv"` or `"pv"` forces one. `kinematic-torque`: `"auto"` = cyclic synchronous torque (10) if listed or 0x6502 absent, else profile torque (4); `"cst"` or `"tq"` forces one; RPDO1 then maps the target torque 0x6071 (per mille of `rated_torque_Nm`) instead of 0x60FF. A mode of the other family is a config error (`the haptic law (simulator.haptic_law) needs a torque mode`); a drive that lists neither mode of the family fails at start-up with the 0x6502 value.)doc"),
    number<&Config::can_rig, &CanRigConfig::steer_encoder_counts_per_rev>(
        "steer_encoder_counts_per_rev", "counts/rev", 1, 1e9,
        R"doc(Counts of the drive's position actual 0x6064 per steer-shaft revolution (motor encoder counts × gear ratio). The default is the original rig's steer encoder (rig-facts.md).)doc"),
    number<&Config::can_rig, &CanRigConfig::velocity_units_per_count_per_s>(
        "velocity_units_per_count_per_s", "drive unit per (count/s)", 1e-9, 1e9,
        R"doc(The drive's velocity unit (0x60FF target, 0x606C actual) per encoder count/s. `1` means the drive works in counts/s. Set it from the drive's manual (factor group).)doc"),
    number<&Config::can_rig, &CanRigConfig::rated_torque_Nm>(
        "rated_torque_Nm", "N·m", 0.001, 1000,
        R"doc(The motor's rated torque, to which 0x6077 refers (rig-facts.md: full scale 10.78 N·m).)doc"),
    number<&Config::can_rig, &CanRigConfig::torque_actual_units_per_rated>(
        "torque_actual_units_per_rated", "units per rated torque", 0.001, 1e9,
        R"doc(Scale of torque actual 0x6077. CiA 402 uses per mille of rated torque.)doc"),
    integer<&Config::can_rig, &CanRigConfig::steer_angle_zero_counts>(
        "steer_angle_zero_counts", "counts", -2147483648, 2147483647,
        R"doc(Position actual at steer angle 0 (handlebar straight). Calibrate it on the rig.)doc"),
    number<&Config::can_rig, &CanRigConfig::max_steer_rate_radps>(
        "max_steer_rate_degps", "deg/s", 1, 2000,
        R"doc(Hard clamp of the velocity command in the backend, as a last line behind `safety.steer_rate_max_degps`. Converted to rad/s. The default is rig-facts.md's ±300 °/s.)doc",
        {.scale = kRadPerDeg}),
};

constexpr Key kSensorKeys[] = {
    boolean<&Config::can_rig, &CanRigConfig::configure_sensor_pdo>(
        "configure_sensor_pdo",
        R"doc(Map the sensor node's TPDO1 by SDO at start. `false`: the node comes pre-configured and is not written to.)doc"),
    integer<&Config::can_rig, &CanRigConfig::sensor_torque_index>(
        "sensor_torque_index", "", 0x1000, 0xFFFF,
        R"doc(Object index of the steer torque (int16). The default is CiA 401 "read analogue input 16-bit". TOML hex literals work.)doc",
        {.default_note = R"((0x6401))"}),
    integer<&Config::can_rig, &CanRigConfig::sensor_torque_sub>("sensor_torque_sub", "", 0, 255,
                                                                R"doc(Its sub-index.)doc"),
    integer<&Config::can_rig, &CanRigConfig::sensor_wheel_count_index>(
        "sensor_wheel_count_index", "", 0x1000, 0xFFFF,
        R"doc(Object index of the rear-wheel count (int32, manufacturer specific).)doc",
        {.default_note = R"((0x2010))"}),
    integer<&Config::can_rig, &CanRigConfig::sensor_wheel_count_sub>("sensor_wheel_count_sub", "", 0, 255,
                                                                     R"doc(Its sub-index.)doc"),
    number<&Config::can_rig, &CanRigConfig::steer_torque_Nm_per_count>(
        "steer_torque_Nm_per_count", "N·m/count", -100, 100,
        R"doc(T = (counts − zero) × this. The default is 43 N·m per half range of 2048 counts (rig-facts.md). A negative value flips the sensor's sign.)doc",
        {.allowed = R"(not 0)", .default_note = R"((43/2048))"}),
    integer<&Config::can_rig, &CanRigConfig::steer_torque_zero_counts>(
        "steer_torque_zero_counts", "counts", -32768, 32767,
        R"doc(Counts at zero torque (the node sends signed counts). Calibrate with hands off.)doc"),
    integer<&Config::can_rig, &CanRigConfig::steer_torque_max_abs_counts>(
        "steer_torque_max_abs_counts", "counts", 1, 32767,
        R"doc(abs(counts − zero) ≥ this is reported as sensor out of range (ADC saturation).)doc"),
    number<&Config::can_rig, &CanRigConfig::rear_wheel_counts_per_rev>(
        "rear_wheel_counts_per_rev", "counts/rev", 1, 1e9,
        R"doc(48 lines × 4 edges × 6 roller ratio (rig-facts.md).)doc"),
    number<&Config::can_rig, &CanRigConfig::rear_wheel_radius_m>(
        "rear_wheel_radius_m", "m", 0.01, 2,
        R"doc(v = r × wheel rate (benchmark rR). Set it to your rear wheel's rolling radius.)doc"),
    integer<&Config::can_rig, &CanRigConfig::speed_window_cycles>(
        "speed_window_cycles", "samples", 2, kMaxFoawWindow,
        R"doc(FOAW window of the speed estimate (rig-facts.md: 32).)doc"),
    number<&Config::can_rig, &CanRigConfig::speed_foaw_error_counts>(
        "speed_foaw_error_counts", "counts", 0.001, 1000, R"doc(FOAW error bound (rig-facts.md: 3).)doc"),
    choice<&Config::can_rig, &CanRigConfig::speed_foaw_best_fit>(
        "speed_foaw_fit", kFoawFitNames,
        R"doc(End fit or best fit, as `rig.virtual.rear_wheel.foaw_fit`.)doc"),
    integer<&Config::can_rig, &CanRigConfig::speed_average_samples>(
        "speed_average_samples", "samples", 1, 16,
        R"doc(Moving average after the FOAW, as `rig.virtual.rear_wheel.average_samples` (firmware: 5).)doc"),
};

// The table in the order of the docs, each group under its sub-heading.
constexpr auto kCanRigKeys =
    concat_keys(grouped("Bus and nodes", kBusKeys), grouped("NMT, heartbeat and SDO timing", kTimingKeys),
                grouped("Drive (CiA 402) scaling", kDriveKeys), grouped("Sensor node", kSensorKeys));

// The tables of this file with their paths, in the order the loader reads them.
const Section kCanRigSections[] = {
    {"rig.can", kCanRigKeys},
};
}  // namespace

std::span<const Section> can_rig_sections() { return kCanRigSections; }
}  // namespace bikesim::config::schema_detail
