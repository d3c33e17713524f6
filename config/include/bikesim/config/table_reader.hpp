#pragma once
// Typed, validated access to one TOML table: every read names a key, a default and an allowed range; every
// key that was not read is an error at finish() (so typos never pass silently). Also records the effective
// values so
// `--check-config` can print them.
#include <toml++/toml.h>

#include <cstdint>
#include <initializer_list>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bikesim/config/config_error.hpp"

namespace bikesim::config {

class EffectiveConfig;

class TableReader {
 public:
  // `table` may be null (section absent: every key takes its default). `path` is the dotted name, e.g.
  // "loop".
  TableReader(const toml::table* table, std::string path, std::string source, EffectiveConfig* effective);

  double number(std::string_view key, double fallback, double min, double max);
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t min, std::int64_t max);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string fallback);
  std::string choice(std::string_view key, std::string fallback, std::span<const std::string_view> allowed);
  std::string choice(std::string_view key, std::string fallback,
                     std::initializer_list<std::string_view> allowed) {
    return choice(key, std::move(fallback),
                  std::span<const std::string_view>(allowed.begin(), allowed.size()));
  }
  // An array of numbers of fixed length, each within [min, max].
  std::vector<double> numbers(std::string_view key, std::vector<double> fallback, std::size_t length,
                              double min, double max);
  // A required array of numbers with min_length..max_length elements, each within [min, max].
  std::vector<double> number_list(std::string_view key, std::size_t min_length, std::size_t max_length,
                                  double min, double max);
  // A nested table; the caller reads it with its own TableReader (and must call finish() on it).
  TableReader sub(std::string_view key);
  // A raw array (e.g. an array of tables, [[phase]]), or null when absent; the caller checks its elements.
  const toml::array* array(std::string_view key);
  [[nodiscard]] bool has(std::string_view key) const;

  // Every key present in the table must have been read (or be a sub-table that was opened).
  void finish() const;

  [[nodiscard]] const std::string& path() const { return path_; }
  // The document named by the unknown-key error (default docs/configuration.md); sub-tables inherit it.
  void set_documentation(std::string doc) { doc_ = std::move(doc); }
  [[nodiscard]] std::string key_name(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, const std::string& value, const std::string& allowed) const;

 private:
  const toml::node* lookup(std::string_view key);
  void record(std::string_view key, const std::string& value);

  const toml::table* table_;
  std::string path_;
  std::string source_;
  EffectiveConfig* effective_;
  std::set<std::string, std::less<>> read_;
  std::string doc_ = "docs/configuration.md";
};

// The effective configuration as "key = value" lines in read order (printed by --check-config).
class EffectiveConfig {
 public:
  void add(std::string key, std::string value) {
    lines_.push_back(std::move(key) + " = " + std::move(value));
  }
  [[nodiscard]] const std::vector<std::string>& lines() const { return lines_; }

 private:
  std::vector<std::string> lines_;
};

}  // namespace bikesim::config
