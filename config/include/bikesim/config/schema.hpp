#pragma once
// The configuration schema: every key of the TOML file described once (table, name, type, unit, default,
// allowed values, documentation). The loader reads and range-checks each key from it (read_keys),
// --check-config prints what it read, and docs/configuration.md is generated from it (bikesim-config-doc).
// Checks that involve several keys stay with their owner (the section readers in config.cpp /
// rig_sections.cpp, the virtual rig, the CAN rig). A key's default is the value of the plain struct it fills
// (config.hpp, rig_config.hpp): written there once.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace bikesim::config {

struct Config;
class TableReader;

enum class KeyType : std::uint8_t { kNumber, kInteger, kBoolean, kString, kChoice, kNumbers };

struct Key;
using KeyRead = void (*)(TableReader&, const Key&, Config&);
using KeyShow = std::string (*)(const Key&, const Config&);

// What the docs add to the generated columns.
struct KeyNotes {
  std::string_view
      allowed;  // appended to the range (a bound that depends on another key, a unit conversion ...)
  std::string_view shown_default;  // replaces the default shown (a default the loader computes)
  std::string_view default_note;   // appended to the default shown ("(= 2000 rad/s²)")
  std::string_view group;          // a sub-heading of the table in the docs ("Bus and nodes")
  double scale = 1.0;  // the struct holds value * scale (deg -> rad): the key's unit is the file's
};

struct Key {
  std::string_view name;
  KeyType type;
  std::string_view unit;  // "" = none
  double min = 0.0;       // kNumber, kNumbers (each element): [min, max]
  double max = 0.0;
  std::int64_t int_min =
      0;  // kInteger: [int_min, int_max]; kNumbers: the array's length (0: see notes.allowed)
  std::int64_t int_max = 0;
  std::span<const std::string_view> choices;  // kChoice, in the order of the enum's values
  std::string_view doc;
  KeyNotes notes;
  KeyRead read = nullptr;  // reads the key from the table into the Config (range-checked)
  KeyShow show = nullptr;  // the value the docs show as default
};

// One TOML table of the schema.
struct Section {
  std::string_view path;  // "" (top level), "loop", "rig.virtual.steering"
  std::span<const Key> keys;
};

// Every table, in the order the loader reads them.
[[nodiscard]] std::span<const Section> schema();
// The keys of one table (throws std::out_of_range for a table the schema does not have).
[[nodiscard]] std::span<const Key> keys_of(std::string_view path);
// One key of a table (throws std::out_of_range for a key the schema does not have), e.g. for a command-line
// option that sets it and so takes its range.
[[nodiscard]] const Key& key_of(std::string_view path, std::string_view name);

// Reads every key of `keys` from `table` into `c`, in order (each read records its effective value).
void read_keys(TableReader& table, std::span<const Key> keys, Config& c);
// A table whose keys the schema reads and checks on its own: the keys of `path` (keys_of), then no other key
// (TableReader::finish).
void read_table(TableReader table, std::string_view path, Config& c);

// The "allowed" text of a key as the docs show it.
[[nodiscard]] std::string allowed_text(const Key& k);

}  // namespace bikesim::config
