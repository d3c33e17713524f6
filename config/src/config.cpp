#include "bikesim/config/config.hpp"

#include <algorithm>
#include <filesystem>
#include <fmt/format.h>

#include "bikesim/config/profiles.hpp"
#include "bikesim/config/rig_id.hpp"
#include "bikesim/config/rig_sections.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/sim/input_file.hpp"

using bikesim::core::kRadPerDeg;

namespace bikesim::config {

namespace {

core::HapticLaw read_haptic_law(TableReader& t) {
  const std::string law = t.choice("haptic_law", "eq3", {"eq3", "torque-ratio", "kinematic-torque", "zero-input"});
  if (law == "torque-ratio") return core::HapticLaw::kTorqueRatio;
  if (law == "kinematic-torque") return core::HapticLaw::kKinematicTorque;
  if (law == "zero-input") return core::HapticLaw::kZeroInput;
  return core::HapticLaw::kEq3;
}

void read_simulator(TableReader t, core::SimulatorConfig& s, const LoopConfig& loop) {
  s.dt_s = 1.0 / loop.rate_hz;
  s.haptic_law = read_haptic_law(t);
  s.upper_assembly_inertia_kgm2 = t.number("upper_assembly_inertia_kgm2", 0.0413, 0.0, 10.0);
  s.full_assembly_inertia_kgm2 = t.number("full_assembly_inertia_kgm2", 0.0828, 1e-6, 10.0);
  if (s.haptic_law == core::HapticLaw::kTorqueRatio && !(s.upper_assembly_inertia_kgm2 > 0.0))
    t.fail("upper_assembly_inertia_kgm2", "0", "haptic_law = \"torque-ratio\" divides by it: must be > 0");
  s.noise.q = t.number("kalman_q", 1.0, 1e-9, 1e9);
  s.noise.r = t.number("kalman_r", 1e-3, 1e-12, 1e9);
  s.speed_epsilon_mps = t.number("speed_epsilon_mps", 0.0, 0.0, 1.0);
  s.speed_quantum_mps = t.number("speed_quantum_mps", 0.0, 0.0, 1.0);
  s.prime_steps = static_cast<int>(t.number("kalman_prime_s", 3.0, 0.0, 60.0) * loop.rate_hz);
  t.finish();
}

LoopConfig read_loop(TableReader t) {
  LoopConfig l;
  l.rate_hz = t.number("rate_hz", l.rate_hz, 100.0, 10000.0);
  l.require_rt = t.boolean("require_rt", l.require_rt);
  l.priority = static_cast<int>(t.integer("priority", l.priority, 1, 99));
  l.cpu = static_cast<int>(t.integer("cpu", l.cpu, -1, 1023));
  l.prefault_stack_kib = static_cast<int>(t.integer("prefault_stack_kib", l.prefault_stack_kib, 16, 8192));
  l.prefault_heap_mib = static_cast<int>(t.integer("prefault_heap_mib", l.prefault_heap_mib, 0, 1024));
  l.max_consecutive_overruns =
      static_cast<int>(t.integer("max_consecutive_overruns", l.max_consecutive_overruns, 1, 100000));
  t.finish();
  return l;
}

SafetyConfig read_safety(TableReader t) {
  SafetyConfig s;
  s.steer_angle_max_deg = t.number("steer_angle_max_deg", s.steer_angle_max_deg, 1.0, 90.0);
  s.fall_roll_deg = t.number("fall_roll_deg", s.fall_roll_deg, 5.0, 89.0);
  s.stale_cycles_max = static_cast<int>(t.integer("stale_cycles_max", s.stale_cycles_max, 1, 1000));
  s.speed_max_mps = t.number("speed_max_mps", s.speed_max_mps, 0.1, 20.0);
  s.perturb_roll_max_Nm = t.number("perturb_roll_max_Nm", s.perturb_roll_max_Nm, 0.1, 1000.0);
  s.perturb_steer_max_Nm = t.number("perturb_steer_max_Nm", s.perturb_steer_max_Nm, 0.1, 50.0);
  s.perturb_duration_max_s = t.number("perturb_duration_max_s", s.perturb_duration_max_s, 0.001, 10.0);
  s.homing_rate_deg_s = t.number("homing_rate_deg_s", s.homing_rate_deg_s, 1.0, 90.0);
  t.finish();
  return s;
}

void read_limits_into_simulator(TableReader& t, core::SimulatorConfig& s) {
  s.max_steer_rate_radps = t.number("steer_rate_max_degps", 300.0, 1.0, 2000.0) * kRadPerDeg;
  s.max_steer_accel_radps2 =
      t.number("steer_accel_max_degps2", core::SimulatorConfig{}.max_steer_accel_radps2 / kRadPerDeg, 10.0, 1e7) * kRadPerDeg;
  s.max_motor_torque_Nm = t.number("motor_torque_max_Nm", s.max_motor_torque_Nm, 0.01, 100.0);
}

}  // namespace

std::string check_initial_state_deg(const std::array<double, 4>& x0_deg, const SafetyConfig& safety) {
  for (double v : x0_deg) {
    if (!std::isfinite(v) || std::abs(v) > kInitialStateMaxDeg)
      return fmt::format("each value must be a finite number in [-{0}, {0}] (deg, deg/s)", kInitialStateMaxDeg);
  }
  if (std::abs(x0_deg[0]) >= safety.fall_roll_deg)
    return fmt::format("the initial roll {} deg must be below safety.fall_roll_deg = {}", x0_deg[0],
                       safety.fall_roll_deg);
  if (std::abs(x0_deg[1]) >= safety.steer_angle_max_deg)
    return fmt::format("the initial steer {} deg must be below safety.steer_angle_max_deg = {}", x0_deg[1],
                       safety.steer_angle_max_deg);
  return {};
}

namespace {

RunConfig read_run(TableReader t, const SafetyConfig& safety) {
  RunConfig r;
  r.speed_mps = t.number("speed_mps", r.speed_mps, 0.0, safety.speed_max_mps);
  r.speed_source = t.choice("speed_source", r.speed_source, {"fixed", "measured"});
  const auto x0 = t.numbers("initial_state_deg", {0.0, 0.0, 0.0, 0.0}, 4, -kInitialStateMaxDeg, kInitialStateMaxDeg);
  for (std::size_t i = 0; i < 4; ++i) r.initial_state_deg[i] = x0[i];
  if (const std::string why = check_initial_state_deg(r.initial_state_deg, safety); !why.empty())
    t.fail("initial_state_deg", fmt::format("[{}, {}, {}, {}]", x0[0], x0[1], x0[2], x0[3]), why);
  r.autostart = t.boolean("autostart", r.autostart);
  r.start_from_measured_steer = t.boolean("start_from_measured_steer", r.start_from_measured_steer);
  r.enable_drive = t.boolean("enable_drive", r.enable_drive);
  t.finish();
  return r;
}

IpcConfig read_ipc(TableReader t) {
  IpcConfig i;
  i.ring_path = t.string("ring_path", i.ring_path);
  i.ring_slots = static_cast<int>(t.integer("ring_slots", i.ring_slots, 1024, 1 << 20));
  if ((i.ring_slots & (i.ring_slots - 1)) != 0)
    t.fail("ring_slots", std::to_string(i.ring_slots), "must be a power of two in [1024, 1048576]");
  i.control_socket = t.string("control_socket", i.control_socket);
  i.group = t.string("group", i.group);
  if (i.group.size() > 32)
    t.fail("group", "\"" + i.group.substr(0, 40) + "...\"", "must be a group name of at most 32 bytes");
  i.control_idle_timeout_s = t.number("control_idle_timeout_s", i.control_idle_timeout_s, 0.1, 3600.0);
  if (i.ring_path.empty()) t.fail("ring_path", "\"\"", "must be a file path");
  if (i.control_socket.empty() || i.control_socket.size() > 107)
    t.fail("control_socket", "\"" + i.control_socket + "\"", "must be a path of 1..107 bytes (sun_path)");
  t.finish();
  return i;
}

DdsConfig read_dds(TableReader t, const std::string& source) {
  DdsConfig d;
  d.enabled = t.boolean("enabled", d.enabled);
  d.domain_id = static_cast<int>(t.integer("domain_id", d.domain_id, 0, 232));
  // Empty: the default profile lookup of ipc/dds ($BIKESIM_DDS_PROFILES_FILE, /etc/bikesim/dds-local.xml, the
  // source tree's config/dds-local.xml). A relative path is relative to this config file's folder.
  const std::string profile = t.string("profile_file", d.profile_file);
  d.profile_file = profile.empty() ? profile : resolve_relative(source, profile);
  d.pose_rate_hz = t.number("pose_rate_hz", d.pose_rate_hz, 1.0, 1000.0);
  d.status_rate_hz = t.number("status_rate_hz", d.status_rate_hz, 0.1, 100.0);
  d.rig_id = t.string("rig_id", host_rig_id());
  if (const std::string why = rig_id_problem(d.rig_id); !why.empty()) t.fail("rig_id", "\"" + d.rig_id + "\"", why);
  t.finish();
  return d;
}

// `source` is the main file (relative paths resolve against its folder); `shown` names it and its drop-ins in errors.
Config build(const toml::table& root, const std::string& source, const std::string& shown) {
  Config c;
  c.source = source;
  EffectiveConfig effective;
  TableReader top(&root, "", shown, &effective);
  c.profile = top.choice("profile", "", {"", "icsc2017", "phobos-2017-09"});

  {
    TableReader model = top.sub("model");
    if (model.has("parameters")) {
      TableReader params = model.sub("parameters");
      c.parameters = read_bicycle_parameters(params);
      params.finish();
    }
    model.finish();
  }
  c.loop = read_loop(top.sub("loop"));
  {
    TableReader limits = top.sub("safety");
    read_limits_into_simulator(limits, c.simulator);
    c.safety = read_safety(std::move(limits));
  }
  read_simulator(top.sub("simulator"), c.simulator, c.loop);
  c.run = read_run(top.sub("run"), c.safety);
  c.ipc = read_ipc(top.sub("ipc"));
  c.dds = read_dds(top.sub("dds"), source);
  {
    TableReader log = top.sub("log");
    c.log.level = log.choice("level", c.log.level, {"trace", "debug", "info", "warn", "error"});
    log.finish();
  }
  {
    TableReader rig = top.sub("rig");
    c.rig_backend = rig.choice("backend", c.rig_backend, {"virtual", "can"});
    read_rig_sections(rig, c);
    rig.finish();
  }
  top.finish();
  check_profile(c, shown);
  c.effective = effective.lines();
  return c;
}

}  // namespace

core::BicycleParameters read_bicycle_parameters(TableReader& table) {
  core::BicycleParameters p;
  for (const auto& f : core::BicycleParameters::fields()) {
    if (!table.has(f.name))
      table.fail(f.name, "missing",
                 fmt::format("all 26 parameters of Meijaard et al. (2007) Table 1 are required ({} in {})", f.name,
                             f.unit));
    p.*(f.member) = table.number(f.name, 0.0, -1e6, 1e6);
  }
  if (auto problem = p.validate()) table.fail("", "the parameter set", *problem);
  return p;
}

std::string resolve_relative(const std::string& source, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || source.empty() || source.front() == '<') return path;
  return (std::filesystem::path(source).parent_path() / p).lexically_normal().string();
}

namespace {

toml::table parse_table(std::string_view toml_text, const std::string& source) {
  try {
    return toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(fmt::format("{}:{}:{}: not valid TOML: {}", source, where.line, where.column, e.description()));
  }
}

// A regular file only, opened without blocking, at most kConfigMaxBytes (sim/input_file.hpp).
std::string read_file(const std::string& path, const char* what) {
  sim::InputFileResult file = sim::read_input_file(path, kConfigMaxBytes, what);
  if (!file.text) throw ConfigError(file.error);
  return std::move(*file.text);
}

// A drop-in replaces values key by key; tables merge recursively (as systemd's drop-ins do for unit files).
void merge_into(toml::table& base, const toml::table& over) {
  for (const auto& [key, node] : over) {
    auto* base_table = base[key].as_table();
    if (base_table && node.is_table()) {
      merge_into(*base_table, *node.as_table());
    } else {
      const auto& name = key;  // clang 14 (the fuzz build) cannot capture a structured binding
      node.visit([&base, &name](const auto& value) { base.insert_or_assign(name, value); });
    }
  }
}

}  // namespace

std::vector<std::string> drop_in_files(const std::string& path) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  std::error_code ec;
  const fs::path dir = drop_in_dir(path);
  if (!fs::is_directory(dir, ec)) return files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".toml" && entry.is_regular_file(ec)) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string drop_in_dir(const std::string& path) { return path + ".d"; }

Config parse_config(std::string_view toml_text, const std::string& source) {
  return build(parse_table(toml_text, source), source, source);
}

Config load_config(const std::string& path) {
  toml::table root = parse_table(read_file(path, "config file"), path);
  std::string shown = path;
  const std::vector<std::string> drop_ins = drop_in_files(path);
  for (const auto& file : drop_ins) {
    merge_into(root, parse_table(read_file(file, "drop-in file"), file));
    shown += (shown.size() == path.size() ? " + drop-ins " : ", ") + std::filesystem::path(file).filename().string();
  }
  Config c = build(root, path, shown);
  c.drop_ins = drop_ins;
  return c;
}

}  // namespace bikesim::config
