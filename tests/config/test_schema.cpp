// The config schema (config/src/schema_*.cpp): complete descriptors, defaults inside their own ranges, the
// loader reading exactly the schema's keys, and the rig keys' ranges written only there.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>

#include "bikesim/config/config.hpp"
#include "bikesim/config/schema.hpp"

using namespace bikesim::config;

TEST_CASE("every key of the schema is described: doc text, a range or choices, a reader") {
  std::size_t keys = 0;
  for (const Section& section : schema()) {
    std::set<std::string_view> names;
    for (const Key& k : section.keys) {
      CAPTURE(section.path);
      CAPTURE(k.name);
      CHECK(names.insert(k.name).second);
      CHECK(!k.doc.empty());
      CHECK((k.read != nullptr));
      if (k.type == KeyType::kNumber || k.type == KeyType::kNumbers) CHECK(k.min <= k.max);
      if (k.type == KeyType::kInteger) CHECK(k.int_min <= k.int_max);
      if (k.type == KeyType::kChoice) CHECK(k.choices.size() >= 2);
      if (k.notes.shown_default.empty()) CHECK((k.show != nullptr));
      ++keys;
    }
  }
  CHECK(keys > 100);
}

// A file that writes every key at the default the docs show: the loader must accept it (a struct default
// outside the schema's range fails here) and echo the same values.
TEST_CASE("the defaults the schema shows are accepted by the loader and are what an empty file gives") {
  const Config defaults{};
  std::string text;
  for (const Section& section : schema()) {
    if (!section.path.empty()) text += "[" + std::string(section.path) + "]\n";
    for (const Key& k : section.keys) {
      if (!k.notes.shown_default.empty()) continue;  // computed at load time (host name, x0, ...)
      text += std::string(k.name) + " = " + k.show(k, defaults) + "\n";
    }
  }
  CAPTURE(text);
  const Config written = parse_config(text, "defaults.toml");
  const Config empty = parse_config("", "empty.toml");
  CHECK(written.effective.size() == empty.effective.size());
  std::set<std::string> from_empty(empty.effective.begin(), empty.effective.end());
  std::size_t same = 0;
  for (const auto& line : written.effective) same += from_empty.count(line);
  // Every line but the rounded ones (10 significant digits in the docs) is the empty file's.
  CHECK(same + 6 >= written.effective.size());
}

TEST_CASE("keys_of names a table the schema does not have") {
  CHECK(keys_of("loop").size() == 7);
  CHECK_THROWS_AS((void)keys_of("no.such.table"), std::out_of_range);
}

TEST_CASE("key_of finds a key of a table by name, and refuses one the schema lacks") {
  for (const Section& section : schema()) {
    for (const Key& k : section.keys) CHECK(&key_of(section.path, k.name) == &k);
  }
  CHECK_THROWS_AS((void)key_of("rig.virtual.rider", "no_such_key"), std::out_of_range);
  CHECK_THROWS_AS((void)key_of("no.such.table", "balance_delay_s"), std::out_of_range);
}

namespace {
// The loader's message for `key = value` alone in table `path`, "" when it accepts it.
std::string rejection_of(std::string_view path, std::string_view key, const std::string& value) {
  try {
    (void)parse_config(fmt::format("[{}]\n{} = {}\n", path, key, value), "range.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

// The keys of the rig tables whose bounds another field can rule out (config::check_virtual_rig,
// config::check_can_rig): at the defaults of the other fields, one of their bounds is refused.
const std::set<std::string> kRelatedKeys = {
    "rig.virtual.steering.upper_inertia_kgm2",
    "rig.virtual.steering.motor_side_inertia_kgm2",
    "rig.virtual.steering.sensor_damping_Nms_per_rad",
    "rig.virtual.torque_sensor.adc_bits",
    "rig.virtual.torque_sensor.adc_zero_counts",
    "rig.virtual.torque_sensor.adc_rate_hz",
    "rig.can.master_node_id",
    "rig.can.drive_node_id",
    "rig.can.sensor_node_id",
    "rig.can.master_heartbeat_period_ms",
    "rig.can.drive_heartbeat_consumer_timeout_ms",
    "rig.can.node_heartbeat_period_ms",
    "rig.can.node_heartbeat_timeout_ms",
};
}  // namespace

// Each rig key's range is written once, in the schema: a value just outside it is refused naming the key and
// the schema's range (the range the docs show), and both bounds are accepted (no second, stricter range in
// the rig checks), except where another field's default rules a bound out (kRelatedKeys).
TEST_CASE("the rig keys' ranges are the schema's: outside refused with its range, both bounds accepted") {
  std::size_t keys = 0;
  for (const Section& section : schema()) {
    if (!section.path.starts_with("rig.")) continue;
    for (const Key& k : section.keys) {
      const std::string name = fmt::format("{}.{}", section.path, k.name);
      CAPTURE(name);
      std::string lo, hi, below, above, range;
      if (k.type == KeyType::kNumber) {
        const double step = std::max(1.0, std::abs(k.max));
        lo = fmt::format("{}", k.min), hi = fmt::format("{}", k.max);
        below = fmt::format("{}", k.min - step), above = fmt::format("{}", k.max + step);
        range = fmt::format("[{}, {}]", k.min, k.max);
      } else if (k.type == KeyType::kInteger) {
        lo = fmt::format("{}", k.int_min), hi = fmt::format("{}", k.int_max);
        if (k.int_min > INT64_MIN) below = fmt::format("{}", k.int_min - 1);
        if (k.int_max < INT64_MAX) above = fmt::format("{}", k.int_max + 1);
        range = fmt::format("[{}, {}]", k.int_min, k.int_max);
      } else {
        continue;
      }
      ++keys;
      for (const std::string& outside : {below, above}) {
        if (outside.empty()) continue;
        const std::string e = rejection_of(section.path, k.name, outside);
        CAPTURE(e);
        CHECK(e.find(name + " = " + outside) != std::string::npos);
        CHECK(e.find(range) != std::string::npos);
      }
      const bool related = kRelatedKeys.count(name) > 0;
      const bool both_bounds =
          rejection_of(section.path, k.name, lo).empty() && rejection_of(section.path, k.name, hi).empty();
      CHECK(both_bounds != related);
    }
  }
  CHECK(keys > 60);
}
