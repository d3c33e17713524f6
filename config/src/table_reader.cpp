#include "bikesim/config/table_reader.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "bikesim/platform/input_file.hpp"

namespace bikesim::config {

namespace {

// A string value as errors show it: shortened and with control characters escaped (never echoed whole).
std::string quoted(std::string_view s) { return "\"" + platform::excerpt_for_message(s) + "\""; }

std::string describe(const toml::node& node) {
  if (const auto* s = node.as_string()) return quoted(s->get());
  if (const auto* i = node.as_integer()) return fmt::format("{}", i->get());
  if (const auto* f = node.as_floating_point()) return fmt::format("{}", f->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "a value of another type";
}

}  // namespace

TableReader::TableReader(const toml::table* table, std::string path, std::string source,
                         EffectiveConfig* effective)
    : table_(table), path_(std::move(path)), source_(std::move(source)), effective_(effective) {}

std::string TableReader::key_name(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TableReader::fail(std::string_view key, const std::string& value, const std::string& allowed) const {
  if (key.empty()) {  // a problem of the whole table (e.g. a cross-check of its keys)
    throw ConfigError(fmt::format("{}: [{}]: {}: {}", source_, path_, value, allowed));
  }
  throw ConfigError(fmt::format("{}: {} = {}: {}", source_, key_name(key), value, allowed));
}

bool TableReader::has(std::string_view key) const { return table_ != nullptr && table_->contains(key); }

const toml::node* TableReader::lookup(std::string_view key) {
  read_.emplace(key);
  return table_ ? table_->get(key) : nullptr;
}

void TableReader::record(std::string_view key, const std::string& value) {
  if (effective_) effective_->add(key_name(key), value);
}

double TableReader::number(std::string_view key, double fallback, double min, double max) {
  double value = fallback;
  if (const auto* node = lookup(key)) {
    if (const auto* f = node->as_floating_point()) {
      value = f->get();
    } else if (const auto* i = node->as_integer()) {
      value = static_cast<double>(i->get());
    } else {
      fail(key, describe(*node), fmt::format("must be a number in [{}, {}]", min, max));
    }
    if (!std::isfinite(value) || value < min || value > max) {
      fail(key, describe(*node), fmt::format("must be a finite number in [{}, {}]", min, max));
    }
  }
  record(key, fmt::format("{}", value));
  return value;
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                                  std::int64_t max) {
  std::int64_t value = fallback;
  if (const auto* node = lookup(key)) {
    const auto* i = node->as_integer();
    if (!i) fail(key, describe(*node), fmt::format("must be an integer in [{}, {}]", min, max));
    value = i->get();
    if (value < min || value > max)
      fail(key, describe(*node), fmt::format("must be an integer in [{}, {}]", min, max));
  }
  record(key, fmt::format("{}", value));
  return value;
}

bool TableReader::boolean(std::string_view key, bool fallback) {
  bool value = fallback;
  if (const auto* node = lookup(key)) {
    const auto* b = node->as_boolean();
    if (!b) fail(key, describe(*node), "must be true or false");
    value = b->get();
  }
  record(key, value ? "true" : "false");
  return value;
}

std::string TableReader::string(std::string_view key, std::string fallback) {
  std::string value = std::move(fallback);
  if (const auto* node = lookup(key)) {
    const auto* s = node->as_string();
    if (!s) fail(key, describe(*node), "must be a string");
    value = s->get();
    // A NUL would silently cut a path at the C API; refuse it.
    if (value.find('\0') != std::string::npos)
      fail(key, describe(*node), "must be a string without NUL characters");
  }
  record(key, fmt::format("\"{}\"", value));
  return value;
}

std::string TableReader::choice(std::string_view key, std::string fallback,
                                std::span<const std::string_view> allowed) {
  const bool present = has(key);
  std::string value = string(key, std::move(fallback));
  for (const auto a : allowed)
    if (a == value) return value;
  if (!present) return value;
  fail(key, quoted(value), fmt::format("must be one of {}", fmt::join(allowed, ", ")));
}

std::vector<double> TableReader::numbers(std::string_view key, std::vector<double> fallback,
                                         std::size_t length, double min, double max) {
  if (!has(key)) {
    read_.emplace(key);
    record(key, fmt::format("[{}]", fmt::join(fallback, ", ")));
    return fallback;
  }
  return number_list(key, length, length, min, max);
}

std::vector<double> TableReader::number_list(std::string_view key, std::size_t min_length,
                                             std::size_t max_length, double min, double max) {
  const std::string allowed =
      min_length == max_length
          ? fmt::format("must be an array of {} numbers, each in [{}, {}]", min_length, min, max)
          : fmt::format("must be an array of {}..{} numbers, each in [{}, {}]", min_length, max_length, min,
                        max);
  const auto* node = lookup(key);
  if (!node) fail(key, "missing", allowed);
  const auto* array = node->as_array();
  if (!array || array->size() < min_length || array->size() > max_length) fail(key, describe(*node), allowed);
  std::vector<double> values;
  for (const auto& element : *array) {
    double v = 0.0;
    if (const auto* f = element.as_floating_point()) {
      v = f->get();
    } else if (const auto* i = element.as_integer()) {
      v = static_cast<double>(i->get());
    } else {
      fail(key, describe(element) + " (in the array)", allowed);
    }
    if (!std::isfinite(v) || v < min || v > max) fail(key, fmt::format("{} (in the array)", v), allowed);
    values.push_back(v);
  }
  record(key, fmt::format("[{}]", fmt::join(values, ", ")));
  return values;
}

TableReader TableReader::sub(std::string_view key) {
  const toml::node* node = lookup(key);
  if (node && !node->is_table()) fail(key, describe(*node), "must be a table");
  TableReader sub_reader(node ? node->as_table() : nullptr, key_name(key), source_, effective_);
  sub_reader.doc_ = doc_;
  return sub_reader;
}

const toml::array* TableReader::array(std::string_view key) {
  const toml::node* node = lookup(key);
  if (node && !node->is_array()) fail(key, describe(*node), "must be an array");
  return node ? node->as_array() : nullptr;
}

void TableReader::finish() const {
  if (!table_) return;
  for (const auto& [k, v] : *table_) {
    if (!read_.contains(k.str())) {
      throw ConfigError(
          fmt::format("{}: unknown key '{}' (check the spelling; the keys of [{}] are documented in "
                      "{})",
                      source_, platform::excerpt_for_message(key_name(k.str())),
                      path_.empty() ? "the top level" : path_, doc_));
    }
  }
}

}  // namespace bikesim::config
