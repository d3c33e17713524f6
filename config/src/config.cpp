#include "bikesim/config/config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "bikesim/config/profiles.hpp"
#include "bikesim/config/rig_id.hpp"
#include "bikesim/config/rig_sections.hpp"
#include "bikesim/config/schema.hpp"
#include "bikesim/core/units.hpp"
#include "bikesim/platform/input_file.hpp"

namespace bikesim::config {

namespace {

void read_simulator(TableReader t, Config& c) {
  auto& s = c.simulator;
  s.dt_s = 1.0 / c.loop.rate_hz;
  read_keys(t, keys_of("simulator"), c);
  if (s.haptic_law == core::HapticLaw::kTorqueRatio && !(s.upper_assembly_inertia_kgm2 > 0.0))
    t.fail("upper_assembly_inertia_kgm2", "0", "haptic_law = \"torque-ratio\" divides by it: must be > 0");
  t.finish();
}

}  // namespace

std::string check_initial_state_deg(const std::array<double, 4>& x0_deg, const SafetyConfig& safety) {
  for (double v : x0_deg) {
    if (!std::isfinite(v) || std::abs(v) > kInitialStateMaxDeg)
      return fmt::format("each value must be a finite number in [-{0}, {0}] (deg, deg/s)",
                         kInitialStateMaxDeg);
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

void read_ipc(TableReader t, Config& c) {
  const IpcConfig& i = c.ipc;
  read_keys(t, keys_of("ipc"), c);
  if (i.ring_path.empty()) t.fail("ring_path", "\"\"", "must be a file path");
  if (i.control_socket.empty() || i.control_socket.size() > 107)
    t.fail("control_socket", "\"" + i.control_socket + "\"", "must be a path of 1..107 bytes (sun_path)");
  t.finish();
}

// `source` is the main file (relative paths resolve against its folder); `shown` names it and its drop-ins in
// errors.
Config build(const toml::table& root, const std::string& source, const std::string& shown) {
  Config c;
  c.source = source;
  EffectiveConfig effective;
  TableReader top(&root, "", shown, &effective);
  read_keys(top, keys_of(""), c);
  {
    TableReader model = top.sub("model");
    if (model.has("parameters")) {
      TableReader params = model.sub("parameters");
      c.parameters = read_bicycle_parameters(params);
      params.finish();
    }
    model.finish();
  }
  read_table(top.sub("loop"), "loop", c);
  read_table(top.sub("safety"), "safety", c);
  read_simulator(top.sub("simulator"), c);
  read_table(top.sub("run"), "run", c);
  read_ipc(top.sub("ipc"), c);
  read_table(top.sub("dds"), "dds", c);
  read_table(top.sub("log"), "log", c);
  {
    TableReader rig = top.sub("rig");
    read_keys(rig, keys_of("rig"), c);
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
                 fmt::format("all 26 parameters of Meijaard et al. (2007) Table 1 are required ({} in {})",
                             f.name, f.unit));
    p.*(f.member) = table.number(f.name, 0.0, -1e6, 1e6);
  }
  try {
    p.check();
  } catch (const core::InvalidParameters& e) {
    table.fail("", "the parameter set", e.what());
  }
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
    throw ConfigError(
        fmt::format("{}:{}:{}: not valid TOML: {}", source, where.line, where.column, e.description()));
  }
}

// A regular file only, opened without blocking, at most kConfigMaxBytes (sim/input_file.hpp).
std::string read_file(const std::string& path, const char* what) {
  platform::InputFileResult file = platform::read_input_file(path, kConfigMaxBytes, what);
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
    // Every *.toml, whatever its type: read_file refuses a FIFO, a device or a directory by name (skipping it
    // silently left the operator believing it applied).
    if (entry.path().extension() == ".toml") files.push_back(entry.path().string());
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
    shown += (shown.size() == path.size() ? " + drop-ins " : ", ") +
             std::filesystem::path(file).filename().string();
  }
  Config c = build(root, path, shown);
  c.drop_ins = drop_ins;
  return c;
}

}  // namespace bikesim::config
