#include "bikesim/config/schema.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "bikesim/config/table_reader.hpp"
#include "schema_builders.hpp"
#include "schema_tables.hpp"

namespace bikesim::config {

namespace schema_detail {

std::string doc_number(double v) {
  const double a = std::abs(v);
  if (a != 0.0 && (a >= 1e5 || a < 1e-3)) {
    const int e = static_cast<int>(std::lround(std::log10(a)));
    if (std::pow(10.0, e) == a) return fmt::format("{}1e{}", v < 0 ? "-" : "", e);
  }
  return fmt::format("{:.10g}", v);
}

}  // namespace schema_detail

std::span<const Section> schema() {
  using namespace schema_detail;
  static const std::vector<Section> sections = [] {
    std::vector<Section> all;
    for (const auto part : {daemon_sections(), virtual_rig_sections(), can_rig_sections()})
      all.insert(all.end(), part.begin(), part.end());
    return all;
  }();
  return sections;
}

std::span<const Key> keys_of(std::string_view path) {
  for (const Section& s : schema())
    if (s.path == path) return s.keys;
  throw std::out_of_range("the config schema has no table [" + std::string(path) + "]");
}

const Key& key_of(std::string_view path, std::string_view name) {
  for (const Key& k : keys_of(path))
    if (k.name == name) return k;
  throw std::out_of_range("the config schema has no key " + std::string(path) + "." + std::string(name));
}

void read_keys(TableReader& table, std::span<const Key> keys, Config& c) {
  for (const Key& k : keys) k.read(table, k, c);
}

void read_table(TableReader table, std::string_view path, Config& c) {
  read_keys(table, keys_of(path), c);
  table.finish();
}

std::string allowed_text(const Key& k) {
  using schema_detail::doc_number;
  std::string range;
  switch (k.type) {
    case KeyType::kNumber: range = fmt::format("[{}, {}]", doc_number(k.min), doc_number(k.max)); break;
    case KeyType::kNumbers:
      range = fmt::format("each in [{}, {}]", doc_number(k.min), doc_number(k.max));
      break;
    case KeyType::kInteger: range = fmt::format("[{}, {}]", k.int_min, k.int_max); break;
    case KeyType::kBoolean: range = "true, false"; break;
    case KeyType::kChoice:
      for (const auto name : k.choices)
        range += (range.empty() ? "`\"" : ", `\"") + std::string(name) + "\"`";
      break;
    case KeyType::kString: break;
  }
  if (k.notes.allowed.empty()) return range;
  return range.empty() ? std::string(k.notes.allowed) : range + "; " + std::string(k.notes.allowed);
}

}  // namespace bikesim::config
