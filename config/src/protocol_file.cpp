#include "bikesim/config/protocol_file.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "bikesim/platform/input_file.hpp"

namespace bikesim::config {

namespace {

constexpr double kMaxTrial_s = 86400.0;

// Each element of an array of tables as a TableReader named "key[i]".
template <class Fn>
void for_each_table(TableReader& parent, std::string_view key, const std::string& source, Fn&& fn) {
  const toml::array* array = parent.array(key);
  if (!array) return;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::string name = parent.key_name(key) + "[" + std::to_string(i) + "]";
    const toml::table* table = (*array)[i].as_table();
    if (!table) throw ConfigError(fmt::format("{}: {}: must be a table ([[{}]])", source, name, key));
    TableReader t(table, name, source, nullptr);
    t.set_documentation("docs/protocols.md");
    fn(t, i);
    t.finish();
  }
}

core::PulseSchedule read_pulse(TableReader& t) {
  core::PulseSchedule s;
  s.axis = t.choice("axis", "roll", {"roll", "steer"}) == "roll" ? core::PulseAxis::kRoll
                                                                 : core::PulseAxis::kSteer;
  s.shape = *core::pulse_shape_from(t.choice("shape", "rectangular", {"rectangular", "half-sine"}));
  if (!t.has("amplitude_Nm")) t.fail("amplitude_Nm", "missing", "every pulse needs an amplitude in N m");
  s.amplitude_Nm = t.number("amplitude_Nm", 0.0, -1000.0, 1000.0);
  s.duration_s = t.number("duration_s", s.duration_s, 0.0, 10.0);
  const bool fixed = t.has("times_s"), random = t.has("count");
  if (fixed == random) {
    t.fail("", fixed ? "both times_s and count" : "neither times_s nor count",
           "give fixed start times (times_s = [...]) or a number of random pulses (count = N), not both");
  }
  if (fixed) {
    s.times_s = t.number_list("times_s", 1, 10000, 0.0, kMaxTrial_s);
    for (const char* key : {"window_s", "min_gap_s", "random_sign"})
      if (t.has(key)) t.fail(key, "given", "only for random pulses (count = N), not with times_s");
  } else {
    s.count = static_cast<int>(t.integer("count", 1, 1, 10000));
    const auto w = t.numbers("window_s", {0.0, -1.0}, 2, -1.0, kMaxTrial_s);
    s.window_s = {w[0], w[1]};
    s.min_gap_s = t.number("min_gap_s", 0.0, 0.0, kMaxTrial_s);
    s.random_sign = t.boolean("random_sign", false);
  }
  return s;
}

std::vector<std::array<double, 2>> read_profile(TableReader& t, const std::string& source) {
  std::vector<std::array<double, 2>> points;
  const toml::array* array = t.array("speed_profile");
  const std::string allowed = "must be an array of [t_s, v_mps] pairs, e.g. [[0, 3], [20, 5]]";
  if (!array || array->empty()) t.fail("speed_profile", "an empty array", allowed);
  for (const auto& element : *array) {
    const toml::array* pair = element.as_array();
    if (!pair || pair->size() != 2 || !(*pair)[0].is_number() || !(*pair)[1].is_number()) {
      throw ConfigError(fmt::format("{}: {}: {}", source, t.key_name("speed_profile"), allowed));
    }
    points.push_back({(*pair)[0].value<double>().value_or(0.0), (*pair)[1].value<double>().value_or(0.0)});
  }
  return points;
}

core::Phase read_phase(TableReader& t, std::size_t index, const std::string& source) {
  core::Phase p;
  p.name = t.string("name", fmt::format("{}", index + 1));
  if (t.has("start_s")) p.start_s = t.number("start_s", 0.0, 0.0, kMaxTrial_s);
  if (!t.has("duration_s"))
    t.fail("duration_s", "missing", "every phase needs a duration in s, in (0, 86400]");
  p.duration_s = t.number("duration_s", 0.0, -kMaxTrial_s, kMaxTrial_s);
  if (!(p.duration_s > 0.0)) t.fail("duration_s", fmt::format("{}", p.duration_s), "must be in (0, 86400] s");
  if (t.has("speed_mps") && t.has("speed_profile"))
    t.fail("", "both speed_mps and speed_profile", "give a set-point or a profile, not both");
  if (t.has("speed_mps")) p.speed_mps = t.number("speed_mps", 0.0, -1000.0, 1000.0);
  if (t.has("speed_profile")) p.speed_profile = read_profile(t, source);
  p.speed_update_s = t.number("speed_update_s", p.speed_update_s, 0.001, 10.0);
  p.reset = t.boolean("reset", false);
  if (t.has("reset_x0_deg")) {
    const auto x = t.numbers("reset_x0_deg", {0, 0, 0, 0}, 4, -1000.0, 1000.0);
    p.reset_x0_deg = std::array<double, 4>{x[0], x[1], x[2], x[3]};
    if (!p.reset) t.fail("reset_x0_deg", "given", "only with reset = true");
  }
  for_each_table(t, "pulse", source,
                 [&](TableReader& pt, std::size_t) { p.pulses.push_back(read_pulse(pt)); });
  return p;
}

}  // namespace

namespace {

ProtocolFile parse_unchecked(std::string_view toml_text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}: line {}: {}", source, e.source().begin.line, e.description()));
  }
  ProtocolFile f;
  f.path = source;
  f.text = std::string(toml_text);
  TableReader top(&root, "", source, nullptr);
  top.set_documentation("docs/protocols.md");
  {
    TableReader t = top.sub("protocol");
    f.protocol.name = t.string("name", std::filesystem::path(source).stem().string());
    f.protocol.description = t.string("description", "");
    f.protocol.seed = static_cast<std::uint64_t>(t.integer("seed", 1, 0, INT64_MAX));
    t.finish();
  }
  for_each_table(top, "phase", source, [&](TableReader& t, std::size_t i) {
    f.protocol.phases.push_back(read_phase(t, i, source));
  });
  for_each_table(top, "marker", source, [&](TableReader& t, std::size_t) {
    core::Marker m;
    if (!t.has("name")) t.fail("name", "missing", "every marker needs a name");
    m.name = t.string("name", "");
    if (m.name.empty()) t.fail("name", "\"\"", "must not be empty");
    if (!t.has("time_s")) t.fail("time_s", "missing", "every marker needs a time in s (trial time)");
    m.time_s = t.number("time_s", 0.0, 0.0, kMaxTrial_s);
    f.protocol.markers.push_back(m);
  });
  top.finish();
  if (f.protocol.phases.empty())
    throw ConfigError(source + ": no [[phase]]: a protocol needs at least one phase");
  return f;
}

}  // namespace

ProtocolFile parse_protocol(std::string_view toml_text, const std::string& source) {
  try {
    return parse_unchecked(toml_text, source);
  } catch (const ProtocolFileError&) {
    throw;
  } catch (const ConfigError& e) {
    throw ProtocolFileError(e.what());  // the table reader's errors, as protocol errors
  }
}

// A regular file only, opened without blocking, at most kProtocolMaxBytes (sim/input_file.hpp), as the
// config.
ProtocolFile load_protocol(const std::string& path) {
  platform::InputFileResult file = platform::read_input_file(path, kProtocolMaxBytes, "protocol file");
  if (!file.text) throw ProtocolFileError(file.error);
  return parse_protocol(*file.text, path);
}

core::TrialLimits trial_limits(const Config& cfg) {
  core::TrialLimits l;
  l.speed_max_mps = cfg.safety.speed_max_mps;
  l.roll_max_Nm = cfg.safety.perturb_roll_max_Nm;
  l.steer_max_Nm = cfg.safety.perturb_steer_max_Nm;
  l.pulse_duration_max_s = cfg.safety.perturb_duration_max_s;
  return l;
}

core::TrialSchedule schedule_protocol(const ProtocolFile& file, const Config& cfg) {
  try {
    return core::expand_protocol(file.protocol, cfg.simulator.dt_s, trial_limits(cfg));
  } catch (const core::ProtocolError& e) {
    throw ProtocolFileError(file.path + ": " + e.what());
  }
}

}  // namespace bikesim::config
