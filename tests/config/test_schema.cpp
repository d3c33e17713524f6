// The config schema (config/src/schema_*.cpp): complete descriptors, defaults inside their own ranges, and
// the loader reading exactly the schema's keys.
#include <doctest/doctest.h>

#include <set>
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
