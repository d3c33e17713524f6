// The schema of the daemon's own tables: the top level, [loop], [safety], [simulator], [run], [ipc], [dds],
// [log] and [rig] (docs/configuration.md is generated from these descriptors).
#include <fmt/format.h>

#include "bikesim/config/choice_names.hpp"
#include "bikesim/config/rig_id.hpp"
#include "bikesim/core/units.hpp"
#include "schema_builders.hpp"
#include "schema_tables.hpp"

namespace bikesim::config::schema_detail {

namespace {

using core::kRadPerDeg;

// floor(kalman_prime_s x loop.rate_hz) steps ([loop] is read before [simulator]).
void read_kalman_prime(TableReader& t, const Key& k, Config& c) {
  c.simulator.prime_steps = static_cast<int>(t.number(k.name, 3.0, k.min, k.max) * c.loop.rate_hz);
}

// At most safety.speed_max_mps ([safety] is read before [run]).
void read_speed(TableReader& t, const Key& k, Config& c) {
  c.run.speed_mps = t.number(k.name, c.run.speed_mps, k.min, c.safety.speed_max_mps);
}

void read_initial_state(TableReader& t, const Key& k, Config& c) {
  auto& x0 = c.run.initial_state_deg;
  const auto v = t.numbers(k.name, {x0.begin(), x0.end()}, x0.size(), k.min, k.max);
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] = v[i];
  if (const std::string why = check_initial_state_deg(x0, c.safety); !why.empty())
    t.fail(k.name, fmt::format("[{}, {}, {}, {}]", v[0], v[1], v[2], v[3]), why);
}

void read_ring_slots(TableReader& t, const Key& k, Config& c) {
  int& slots = c.ipc.ring_slots;
  slots = static_cast<int>(t.integer(k.name, slots, k.int_min, k.int_max));
  if ((slots & (slots - 1)) != 0)
    t.fail(k.name, std::to_string(slots),
           fmt::format("must be a power of two in [{}, {}]", k.int_min, k.int_max));
}

void read_group(TableReader& t, const Key& k, Config& c) {
  std::string& group = c.ipc.group;
  group = t.string(k.name, group);
  if (group.size() > 32)
    t.fail(k.name, "\"" + group.substr(0, 40) + "...\"", "must be a group name of at most 32 bytes");
}

// Empty: the default profile lookup of ipc/dds. A relative path is relative to this config file's folder.
void read_profile_file(TableReader& t, const Key& k, Config& c) {
  const std::string profile = t.string(k.name, c.dds.profile_file);
  c.dds.profile_file = profile.empty() ? profile : resolve_relative(c.source, profile);
}

void read_rig_id(TableReader& t, const Key& k, Config& c) {
  c.dds.rig_id = t.string(k.name, host_rig_id());
  if (const std::string why = rig_id_problem(c.dds.rig_id); !why.empty())
    t.fail(k.name, "\"" + c.dds.rig_id + "\"", why);
}

const Key kTopKeys[] = {
    choice<&Config::profile>(
        "profile", kProfileNames,
        R"doc(Declares that the file reproduces a firmware era of the original rig (`config/profiles/NAME.toml`; see the rules above): the loader refuses any value that contradicts the profile.)doc"),
};

const Key kLoopKeys[] = {
    number<&Config::loop, &LoopConfig::rate_hz>(
        "rate_hz", "Hz", 100, 10000,
        R"doc(Loop rate. The period T = 1/rate_hz is the absolute-deadline period (`clock_nanosleep`, `TIMER_ABSTIME`), the time step of the zero-order-hold discretisation Ad, Bd (`simulator` dt), the ring's period, and the unit of `--duration` and `kalman_prime_s`. The default of 1 kHz is the paper's (seed paper §2; rig-facts.md "Dynamics loop 1 kHz"). Lower it on a slow or noisy machine. `rig.can.cycle_period_us` is **not** derived from it.)doc"),
    boolean<&Config::loop, &LoopConfig::require_rt>(
        "require_rt",
        R"doc(`true`: refuse to run (exit 77) unless `mlockall`, `SCHED_FIFO` at `priority` and the CPU affinity all succeed. `false`: warn once and run best effort. The real rig needs `true`, so that you get deterministic 1 ms cycles or no run at all. `config/virtual.toml` sets `false` for developer machines without `CAP_SYS_NICE` or a memlock limit.)doc"),
    integer<&Config::loop, &LoopConfig::priority>(
        "priority", "", 1, 99,
        R"doc(The `SCHED_FIFO` priority of the RT thread only. The logger and socket threads stay `SCHED_OTHER`. The shipped unit grants `LimitRTPRIO=95`, so values above 95 fail under systemd. On PREEMPT_RT, check it against the priority of the CAN interface's IRQ thread (50 by default), which the loop waits for.)doc"),
    integer<&Config::loop, &LoopConfig::cpu>(
        "cpu", "", -1, 1023,
        R"doc(Pins the RT thread to this CPU. `-1` means no affinity. `rig.toml` uses `1`. Pick a CPU kept free of other work (`isolcpus=`, systemd `CPUAffinity=` for everything else).)doc"),
    integer<&Config::loop, &LoopConfig::prefault_stack_kib>(
        "prefault_stack_kib", "KiB", 16, 8192,
        R"doc(Stack touched before the loop starts, so that the RT thread never takes a page fault on its stack. Raise it only if a future RT path needs a deeper stack.)doc"),
    integer<&Config::loop, &LoopConfig::prefault_heap_mib>(
        "prefault_heap_mib", "MiB", 0, 1024,
        R"doc(Heap allocated and touched at start-up, then kept: the process never trims its heap and never serves large blocks from fresh mmaps (`M_TRIM_THRESHOLD = -1`, `M_MMAP_MAX = 0`, always set), so that allocations of non-RT threads do not page-fault the locked process later. `0` turns this off.)doc"),
    integer<&Config::loop, &LoopConfig::max_consecutive_overruns>(
        "max_consecutive_overruns", "cycles", 1, 100000,
        R"doc(FAULT after this many consecutive cycles that missed their deadline. Missed periods are skipped and counted (docs/design.md §4). Lower it for a stricter rig. Raise it only for experiments on a loaded, non-RT machine.)doc"),
};

const Key kSafetyKeys[] = {
    number<&Config::simulator, &core::SimulatorConfig::max_steer_rate_radps>(
        "steer_rate_max_degps", "deg/s", 1, 2000,
        R"doc(Clamp on the steer-rate command δ̇⁺ sent to the motor (Algorithm 1 step 6). Converted to rad/s. The default is the firmware's clamp of ±300 °/s (rig-facts.md; ±100 °/s in the March 2017 version). Lower it for first tests with a new rider. The CAN backend has its own hard clamp `rig.can.max_steer_rate_degps`, and the drive has its own, so the smallest of them wins.)doc",
        {.scale = kRadPerDeg}),
    number<&Config::simulator, &core::SimulatorConfig::max_steer_accel_radps2>(
        "steer_accel_max_degps2", "deg/s²", 10, 1e7,
        R"doc(Limits how much the steer-rate command may change per cycle: the change is at most `steer_accel_max × T`. Converted to rad/s². The default (2000 rad/s², i.e. 2 rad/s per 1 ms cycle) only guards against jumps. It is a project choice, not from the rig. Lower it to soften the handlebar's response to sudden estimate changes.)doc",
        {.default_note = R"((= 2000 rad/s², `core::SimulatorConfig`'s default))", .scale = kRadPerDeg}),
    number<&Config::simulator, &core::SimulatorConfig::max_motor_torque_Nm>(
        "motor_torque_max_Nm", "N·m", 0.01, 100,
        R"doc(`haptic_law = "kinematic-torque"` only: the clamp of the motor-torque command (default: the motor's full scale, rig-facts.md). The CAN backend also never exceeds `rig.can.rated_torque_Nm`, the virtual drive its `torque_limit_Nm`.)doc"),
    number<&Config::safety, &SafetyConfig::steer_angle_max_deg>(
        "steer_angle_max_deg", "deg", 1, 90,
        R"doc(If the **measured** handlebar angle exceeds this, the daemon enters FAULT (`steer beyond end-stop`): quick stop, then the drive is disabled. It also bounds δ0 in `run.initial_state_deg`, and the angles that `reset` accepts are bounded by min(`fall_roll_deg`, `steer_angle_max_deg`). Set it inside the rig's mechanical range. On the virtual rig that range is `rig.virtual.steering.end_stop_angle_deg` = 60°.)doc"),
    number<&Config::safety, &SafetyConfig::fall_roll_deg>(
        "fall_roll_deg", "deg", 5, 89,
        R"doc(If the **model's** roll angle exceeds this, the state becomes FALLEN. The linearised Whipple model is meaningless far from upright, so the handlebars are held still until `reset`. It also bounds φ0. Raise it with care: the linear model's error grows with φ.)doc"),
    integer<&Config::safety, &SafetyConfig::stale_cycles_max>(
        "stale_cycles_max", "cycles", 1, 1000,
        R"doc(FAULT (`stale rig data`) after this many consecutive cycles in which the rig reported stale steer-angle, steer-torque or speed data (10 ms at 1 kHz). The CAN backend has its own `rig.can.stale_cycles_to_fault`.)doc"),
    number<&Config::safety, &SafetyConfig::speed_max_mps>(
        "speed_max_mps", "m/s", 0.1, 20,
        R"doc(The largest speed `set-speed` accepts, and the upper bound of `run.speed_mps`.)doc"),
    number<&Config::safety, &SafetyConfig::perturb_roll_max_Nm>(
        "perturb_roll_max_Nm", "N·m", 0.1, 1000,
        R"doc(The largest roll-torque pulse amplitude `perturb` accepts. The roll torque T_φ acts only on the model; the rider feels it through the steer dynamics.)doc"),
    number<&Config::safety, &SafetyConfig::perturb_steer_max_Nm>(
        "perturb_steer_max_Nm", "N·m", 0.1, 50,
        R"doc(The largest steer-torque pulse amplitude `perturb` accepts. It enters the model's T_δ, so the motor moves the bars in response. Keep it small with a rider on the rig.)doc"),
    number<&Config::safety, &SafetyConfig::perturb_duration_max_s>(
        "perturb_duration_max_s", "s", 0.001, 10,
        R"doc(The longest perturbation pulse `perturb` accepts.)doc"),
    number<&Config::safety, &SafetyConfig::homing_rate_deg_s>("homing_rate_deg_s", "deg/s", 1, 90,
                                                              R"doc(After `reset` and `clear-fault` the motor moves the handlebars to the steer angle δ0 of the reset state (the `--x0-deg` given, else `run.initial_state_deg`) at most this fast, then the model restarts exactly at x0 (docs/design.md §15). This is how the bars come back from beyond the end-stop or from a fall. The state is READY while they move; `resume` is refused until they arrive. If they have not arrived after 2 × 2 × `steer_angle_max_deg` / this + 1 s, the daemon enters FAULT (`steer beyond end-stop`). Lower it with a rider on the rig. With `haptic_law = "kinematic-torque"` the drive takes torques, so the move is a velocity loop in torque (`simulator.full_assembly_inertia_kgm2` × 2π·5 Hz × the rate error, within `motor_torque_max_Nm`). With `run.enable_drive = false` nothing moves the bars: `reset` restarts where they are.)doc"),
};

const Key kSimulatorKeys[] = {
    choice<&Config::simulator, &core::SimulatorConfig::haptic_law>(
        "haptic_law", kHapticLawNames,
        R"doc(How the rider's torque T_δ on the virtual bicycle follows from the measurements (`core/include/bikesim/core/haptic_law.hpp`). **`eq3`**: T_δ = I_δu·[A(v⁻)x̂⁻]₅ − T_S (the seed paper's eq. 3–4; velocity mode). **`torque-ratio`**: T_δ = T_k + (I_full/I_δu)·(T_k − T_m) with T_k = −T_S (the firmware's sensor sign) and T_m the drive's torque actual: the September 2017 firmware (oliverlee/phobos; rig-facts.md), velocity mode. **`kinematic-torque`**: the static equations (g·K0 + v²·K2)[φ δ]ᵀ = [0 T_δ]ᵀ with T_φ = 0 give T_δ = (K11 − K01·K10/K00)·δ from the measured steer and φ = −K01/K00·δ; the drive runs in **torque mode** (CiA 402 cyclic synchronous torque, mode 10, or profile torque, mode 4) and commands T_m = −T_δ, clamped to `safety.motor_torque_max_Nm` (phobos `projects/src/haptic.cc`, `Handlebar0`; the kinematic program of the same rig). The benchmark bicycle's static steer stiffness is negative below about 7 m/s, so there the bars drift away from straight ahead unless the rider holds them. **`zero-input`**: T_δ = 0, the rider's torque is ignored (the rig's zero-input program), velocity mode. Perturbations add to T_δ in every law (in kinematic-torque, a steer pulse adds to the motor torque). The law fixes the drive mode (`rig.can.drive_mode` must agree), so it changes only with a restart, never mid-run.)doc"),
    number<&Config::simulator, &core::SimulatorConfig::upper_assembly_inertia_kgm2>(
        "upper_assembly_inertia_kgm2", "kg·m²", 0, 10,
        R"doc(I_δu in eq. 3–4 of the seed paper: T_δ = I_δu·δ̈ − T_S, and the denominator of the torque-ratio law. It is the inertia above the torque sensor (handlebar, stem and shaft), which the sensor does not see. The default is the physical value (rig-facts.md). The March 2017 firmware (Fig. 3a) used 0.1314 in eq. 3 (profile `icsc2017`). Measure and set it when the handlebar changes (added weights, a different bar). It is not linked to `rig.virtual.steering.upper_inertia_kgm2`: keep the two equal unless you study a mismatch.)doc",
        {.allowed = R"(> 0 for torque-ratio)"}),
    number<&Config::simulator, &core::SimulatorConfig::full_assembly_inertia_kgm2>(
        "full_assembly_inertia_kgm2", "kg·m²", 1e-6, 10,
        R"doc(I_full of the torque-ratio law: the full steering assembly (rig-facts.md, without added weight). Unused by the other laws.)doc"),
    number<&Config::simulator, &core::SimulatorConfig::noise, &core::KalmanNoise::q>(
        "kalman_q", "– (scale)", 1e-9, 1e9,
        R"doc(Process-noise scale: Q = q·(0.1°)²·Q0(dt) (rig-facts.md). `1` is the paper-era log's value (used with eq. 3; `rig.toml` and `virtual.toml` use it) and `10` the September 2017 firmware's, which ran it with the torque-ratio law, not eq. 3. The steer-rate gain on the steer innovation is about 10× smaller at q = 10, r = 1 (0.061 vs 0.661). A larger q trusts the measured steer angle more than the model.)doc"),
    number<&Config::simulator, &core::SimulatorConfig::noise, &core::KalmanNoise::r>(
        "kalman_r", "– (scale)", 1e-12, 1e9,
        R"doc(Measurement-noise scale: R = r·diag(0.1, 0.008)·π/180 for z = [ψ pseudo-measurement, δ] (rig-facts.md). `1/1000` is the paper-era value and `1` the September 2017 value.)doc"),
    number<&Config::simulator, &core::SimulatorConfig::speed_epsilon_mps>(
        "speed_epsilon_mps", "m/s", 0, 1,
        R"doc(Ad and Bd (a matrix exponential) are recomputed only when v has moved more than this from the speed they were computed at. `0` recomputes on every change (docs/design.md §3). With `speed_source = "measured"` the speed changes almost every cycle. A small ε (the firmware quantised v to 0.1 m/s, rig-facts.md) saves that cost at the price of a model that is up to ε off.)doc"),
    number<&Config::simulator, &core::SimulatorConfig::speed_quantum_mps>(
        "speed_quantum_mps", "m/s", 0, 1,
        R"doc(The model's speed v⁺ changes only in steps: the input speed (fixed or measured) replaces it when they differ by at least this much; then A(v), Ad and Bd follow. `0` follows every change. The firmware re-discretized when v had changed by 0.1 m/s (rig-facts.md; both profiles set 0.1). Unlike `speed_epsilon_mps` (which only delays the recomputation of Ad, Bd), the held speed is the model's speed everywhere, also in A(v⁻) of eq. 4 and in the record.)doc"),
    custom_number(
        "kalman_prime_s", "s", 0.0, 60.0,
        R"doc(At start-up the covariance P (from P0 = I) is propagated for this long, `floor(kalman_prime_s × rate_hz)` steps, before the loop runs. The first cycles then use a settled gain (rig-facts.md: "primed for 3 s"). This is done before the RT loop starts, never inside it. `reset` keeps the primed covariance.)doc",
        {.shown_default = "`3`"}, &read_kalman_prime),
};

const Key kRunKeys[] =
    {
        custom(
            number<&Config::run, &RunConfig::speed_mps>(
                "speed_mps", "m/s", 0.0, 20.0,
                R"doc(The forward speed v of the virtual bicycle while `speed_source = "fixed"`. The Kalman covariance is primed at this speed at start-up, and `reset` restarts at the current fixed speed. The default 5.0 m/s is the paper's (Fig. 3, "constant v = 5.0 m/s"). It lies inside the benchmark bicycle's self-stable range 4.29–6.02 m/s (`tests/reference/benchmark.json` → `critical_speeds`). `bikesimctl set-speed V` changes it at run time.)doc",
                {.allowed = "at most `safety.speed_max_mps`"}),
            &read_speed),
        choice<&Config::run, &RunConfig::speed_source>(
            "speed_source", kSpeedSourceNames,
            R"doc(`"fixed"`: v = `speed_mps`, as in the paper's runs (rig-facts.md). `"measured"`: v = the rear-wheel encoder's FOAW speed estimate every cycle. On the CAN rig this comes from the sensor node; on the virtual rig it comes from `rig.virtual.speed_profile` through the simulated encoder. `set-speed` switches back to fixed. With `"measured"`, also consider `simulator.speed_epsilon_mps`.)doc"),
        custom_numbers(
            "initial_state_deg", "deg, deg, deg/s, deg/s", -kInitialStateMaxDeg, kInitialStateMaxDeg, 4,
            R"doc(x0 = [φ roll, δ steer, φ̇, δ̇], with ψ0 = 0. Converted to radians. This is the state a run starts from, and on the virtual rig the handlebars also start at δ0 and δ̇0. `bikesimctl reset` (without its own x0) restarts from here. The steer is physical, so a reset first moves the handlebars to δ0 (at `safety.homing_rate_deg_s`) and then restarts with δ̇ = 0. The paper's Fig. 3 uses `[22.72302, 13.15809, 29.94748, 42.86906]` (full precision in `tests/reference/README.md`, used in `config/profiles/icsc2017.toml`).)doc",
            {.allowed = "abs(φ0) < `safety.fall_roll_deg`; abs(δ0) < `safety.steer_angle_max_deg`",
             .shown_default = "`[0, 0, 0, 0]`"},
            &read_initial_state),
        boolean<&Config::run, &RunConfig::autostart>(
            "autostart",
            R"doc(`true`: READY → RUNNING as soon as the rig is enabled, and again after `reset` or `clear-fault`. `false`: stay READY with the handlebars held still until `bikesimctl resume`. The real rig (`rig.toml`) uses `false` so that the motor never moves before the operator says so.)doc"),
        boolean<&Config::run, &RunConfig::start_from_measured_steer>(
            "start_from_measured_steer",
            R"doc(`true`: at the first fresh steer reading the run's x0 takes δ from the handlebars and δ̇ = 0, as the firmware started from x̂₀ = [0, 0, δ_measured, 0, 0] (rig-facts.md). `rig.toml` sets `true`. `false`: x0 as configured (on the virtual rig the bars start at δ0 anyway). It never changes mid-run: `reset` moves the bars back to that angle (at `safety.homing_rate_deg_s`).)doc"),
        boolean<&Config::run, &RunConfig::enable_drive>("enable_drive",
                                                        R"doc(`false`: the daemon starts the rig but leaves the drive **disabled**: the handlebars are free, the state stays READY (`resume` is rejected; `reset` restarts the model where the bars are, without moving them; `clear-fault` clears a fault of the loop's own at once, never enables the drive, and is rejected for a fault the rig latched itself, which needs the drive's fault reset), measurements go on. For `bikesimctl calibrate torque-sign`, which needs free bars; put it in a drop-in (`[run] enable_drive = false`) and remove it afterwards.)doc"),
};

const Key kIpcKeys[] = {
    string<&Config::ipc, &IpcConfig::ring_path>(
        "ring_path",
        R"doc(The file of the state ring that `bikesimctl status/watch/record` and the DDS publisher read. It is created `O_EXCL\|O_NOFOLLOW`, mode 0640. The default lies in the runtime directory `/run/bikesim` (the unit's `RuntimeDirectory=bikesim`, the package's tmpfiles.d entry, `tools/run-main`), where `bikesimctl` looks without flags (docs/design.md §16). Give a second daemon on the same machine its own path, and its readers `--config` of that daemon. Keep it in a directory only the daemon's user can write (bikesimd warns about a world-writable one such as `/dev/shm`), and never name a file of your own: bikesimd replaces only a ring of its own whose writer is gone, and refuses to start (exit 78) on anything else there (docs/design.md §13).)doc",
        {.allowed = R"(a non-empty path; used as written (not resolved against the config folder))"}),
    custom(
        integer<&Config::ipc, &IpcConfig::ring_slots>(
            "ring_slots", "slots", 1024, 1 << 20,
            R"doc(Ring length. Each slot is 256 B and holds one cycle, so the default is 16 s of history at 1 kHz (4 MiB). Raise it if slow readers (a recorder on a loaded machine) report lapped samples.)doc",
            {.allowed = "a power of two"}),
        &read_ring_slots),
    string<&Config::ipc, &IpcConfig::control_socket>(
        "control_socket",
        R"doc(The Unix stream socket for `bikesimctl` commands (mode 0660, group `bikesim`). Its parent folder is created if missing. Change it for a second daemon or a user without `/run/bikesim`.)doc",
        {.allowed = R"(a path of 1..107 bytes (the `sun_path` limit); used as written)"}),
    custom(
        string<&Config::ipc, &IpcConfig::group>(
            "group",
            R"doc(The group the ring and the socket are given to, so that its members can read the ring and send commands. When no such group exists on the host, both keep the daemon's own group and bikesimd logs one warning naming the group and the two files (create it with `systemd-sysusers`, as the package does). `""` leaves the group alone, without a warning.)doc",
            {.allowed = R"(a group name of at most 32 bytes, or `""`)"}),
        &read_group),
    number<&Config::ipc, &IpcConfig::control_idle_timeout_s>(
        "control_idle_timeout_s", "s", 0.1, 3600,
        R"doc(A control connection that sends no complete request line for this long is told so and closed, so that idle connections cannot hold the slots (16 in all, 8 per user, then 4 probation slots for `shutdown`/`pause`/`status`; docs/design.md §8 "Connection limits"). `bikesimctl` sends its request at once, so the default only matters for clients that connect and wait. Raise it for a hand-driven session (`socat`) that types slowly.)doc"),
};

const Key kDdsKeys[] = {
    boolean<&Config::dds, &DdsConfig::enabled>(
        "enabled",
        R"doc(Publish `bikesim/pose` and `bikesim/status` from a non-RT thread that reads the state ring. Its threads are created before the RT thread switches to `SCHED_FIFO`. The profiles set `false`, so that a developer run needs no DDS.)doc"),
    integer<&Config::dds, &DdsConfig::domain_id>(
        "domain_id", "", 0, 232,
        R"doc(DDS domain. The default is not 0, so the rig never meets other DDS users on the default domain. 232 is the largest id whose RTPS ports fit in 16 bits with the standard port mapping. Subscribers (`bikesimctl pose --domain`, Unity) must use the same id.)doc"),
    custom(
        string<&Config::dds, &DdsConfig::profile_file>(
            "profile_file",
            R"doc(Fast DDS XML profile with the transports. The participant profile used is the one marked `is_default_profile="true"`, else the first `<participant profile_name=…>`. `dds-local.xml` is loopback only; `rig.toml` uses `dds-lab.xml` (profile `bikesim_lab`) for the lab link to the visualisation PC: set its two addresses, `RIG_ADDRESS` and `VIS_ADDRESS`, by hand or with the `sed` line in its header (the visualisation PC uses the same file's `bikesim_lab_vis` profile with `--allow-remote`). Every profile except `bikesim_lab` is checked to stay on the host: no built-in transports, one user transport, either SHM or UDPv4 with `interfaceWhiteList` 127.0.0.1, unicast discovery on 127.0.0.1. A violation, or a file that cannot be read, stops the daemon at start-up with exit 1 (not at `--check-config`). The empty default finds the loopback profile wherever the config file lives.)doc",
            {.allowed =
                 R"(a readable Fast DDS XML file; **relative paths are relative to the config file's folder**)",
             .default_note =
                 R"((the default lookup: `$BIKESIM_DDS_PROFILES_FILE`, else `/etc/bikesim/dds-local.xml`, else the source tree's `config/dds-local.xml`))"}),
        &read_profile_file),
    number<&Config::dds, &DdsConfig::pose_rate_hz>(
        "pose_rate_hz", "Hz", 1, 1000,
        R"doc(Rate of `bikesim/pose` samples (BEST_EFFORT, KEEP_LAST 1). The default is the paper's visualisation rate ("a rate of 120 Hz", seed paper; rig-facts.md). Match it to the display's frame rate. The pose's pitch (Newton–Raphson, rig-facts.md) is solved at this rate.)doc"),
    number<&Config::dds, &DdsConfig::status_rate_hz>(
        "status_rate_hz", "Hz", 0.1, 100,
        R"doc(Rate of `bikesim/status` (RELIABLE, TRANSIENT_LOCAL depth 1).)doc"),
    custom(
        string<&Config::dds, &DdsConfig::rig_id>(
            "rig_id",
            R"doc(The **DDS key** of `bikesim/pose` and `bikesim/status`: every daemon on a domain is an instance of its own (readers keep the last samples per rig), so several rigs on one domain are told apart by any subscriber (`bikesimctl pose --rig ID`, `dds-status --rig ID`, bikesim-bridge, the viewer's one bicycle per rig). Give each rig of a lab its own id when two rigs could share a host name.)doc",
            {.allowed = R"(1..64 bytes of printable ASCII without spaces (0x21..0x7e))",
             .shown_default = R"(the host name (`gethostname`; `"rig"` if it has none))"}),
        &read_rig_id),
};

const Key kLogKeys[] = {
    choice<&Config::log, &LogConfig::level>(
        "level", kLogLevelNames,
        R"doc(Level of the daemon's asynchronous logger (stderr, which goes to the journal under systemd). The RT thread never logs. Use `"debug"` when bringing up a CAN rig (SDO traffic, state transitions) and `"warn"` for long experiments.)doc"),
};

const Key kRigKeys[] = {
    choice<&Config::rig_backend>(
        "backend", kRigBackendNames,
        R"doc(Which `hal::Rig` the daemon drives. `"virtual"` is the simulated physical rig in-process (`hal/sim`, configured by `[rig.virtual]`). `"can"` is SocketCAN with CiA 301/402 (`hal/can`, configured by `[rig.can]`): the real rig, or the `bikesim-rig` emulator on vcan.)doc"),
};

// The tables of this file with their paths, in the order the loader reads them.
const Section kDaemonSections[] = {
    {"", kTopKeys},    {"loop", kLoopKeys}, {"safety", kSafetyKeys}, {"simulator", kSimulatorKeys},
    {"run", kRunKeys}, {"ipc", kIpcKeys},   {"dds", kDdsKeys},       {"log", kLogKeys},
    {"rig", kRigKeys},
};
}  // namespace

std::span<const Section> daemon_sections() { return kDaemonSections; }
}  // namespace bikesim::config::schema_detail
