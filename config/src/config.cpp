#include "bikesim/config/config.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "bikesim/config/rig_sections.hpp"
#include "bikesim/core/units.hpp"

using bikesim::core::kRadPerDeg;

namespace bikesim::config {

namespace {

void read_simulator(TableReader t, core::SimulatorConfig& s, const LoopConfig& loop) {
  s.dt_s = 1.0 / loop.rate_hz;
  s.upper_assembly_inertia_kgm2 = t.number("upper_assembly_inertia_kgm2", 0.0413, 0.0, 10.0);
  s.noise.q = t.number("kalman_q", 1.0, 1e-9, 1e9);
  s.noise.r = t.number("kalman_r", 1e-3, 1e-12, 1e9);
  s.speed_epsilon_mps = t.number("speed_epsilon_mps", 0.0, 0.0, 1.0);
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
}

RunConfig read_run(TableReader t, const SafetyConfig& safety) {
  RunConfig r;
  r.speed_mps = t.number("speed_mps", r.speed_mps, 0.0, safety.speed_max_mps);
  r.speed_source = t.choice("speed_source", r.speed_source, {"fixed", "measured"});
  const auto x0 = t.numbers("initial_state_deg", {0.0, 0.0, 0.0, 0.0}, 4, -1000.0, 1000.0);
  for (std::size_t i = 0; i < 4; ++i) r.initial_state_deg[i] = x0[i];
  if (std::abs(r.initial_state_deg[0]) >= safety.fall_roll_deg)
    t.fail("initial_state_deg", fmt::format("{}", r.initial_state_deg[0]),
           fmt::format("the initial roll must be below safety.fall_roll_deg = {}", safety.fall_roll_deg));
  if (std::abs(r.initial_state_deg[1]) >= safety.steer_angle_max_deg)
    t.fail("initial_state_deg", fmt::format("{}", r.initial_state_deg[1]),
           fmt::format("the initial steer must be below safety.steer_angle_max_deg = {}", safety.steer_angle_max_deg));
  r.autostart = t.boolean("autostart", r.autostart);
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
  t.finish();
  return d;
}

Config build(const toml::table& root, const std::string& source) {
  Config c;
  c.source = source;
  EffectiveConfig effective;
  TableReader top(&root, "", source, &effective);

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

Config parse_config(std::string_view toml_text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError(fmt::format("{}:{}:{}: not valid TOML: {}", source, where.line, where.column, e.description()));
  }
  return build(root, source);
}

Config load_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot read the config file (missing or not readable)", path));
  std::stringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path);
}

}  // namespace bikesim::config
