#pragma once
// The builders of the schema's tables (schema_*.cpp): one call per key, naming the struct member it fills by
// its path from Config (a pack of member pointers), so that the reader, the effective values and the docs
// share one descriptor.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <string>
#include <type_traits>

#include "bikesim/config/config.hpp"
#include "bikesim/config/schema.hpp"
#include "bikesim/config/table_reader.hpp"

// GCC 11 warns about the members a designated initializer leaves out ({.group = "..."}), though they take
// their defaults by definition (GCC bug 96868); the schema tables rely on that.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

namespace bikesim::config::schema_detail {

template <auto... Path>
auto& member(Config& c) {
  return (c.*....*Path);
}
template <auto... Path>
const auto& member(const Config& c) {
  return (c.*....*Path);
}

// A number as the docs show it: powers of ten from 1e5 and below 1e-3 as "1eN", else 10 significant digits.
std::string doc_number(double v);

template <auto... Path>
void read_number(TableReader& t, const Key& k, Config& c) {
  auto& v = member<Path...>(c);
  v = t.number(k.name, v / k.notes.scale, k.min, k.max) * k.notes.scale;
}

template <auto... Path>
void read_integer(TableReader& t, const Key& k, Config& c) {
  auto& v = member<Path...>(c);
  using T = std::remove_cvref_t<decltype(v)>;
  v = static_cast<T>(t.integer(k.name, static_cast<std::int64_t>(v), k.int_min, k.int_max));
}

template <auto... Path>
void read_boolean(TableReader& t, const Key& k, Config& c) {
  auto& v = member<Path...>(c);
  v = t.boolean(k.name, v);
}

template <auto... Path>
void read_string(TableReader& t, const Key& k, Config& c) {
  auto& v = member<Path...>(c);
  v = t.string(k.name, v);
}

// An enum (or bool) whose values index k.choices.
template <auto... Path>
void read_choice(TableReader& t, const Key& k, Config& c) {
  auto& v = member<Path...>(c);
  using T = std::remove_cvref_t<decltype(v)>;
  if constexpr (std::is_same_v<T, std::string>) {
    v = t.choice(k.name, v, k.choices);
  } else {
    const std::string name = t.choice(k.name, std::string(k.choices[static_cast<std::size_t>(v)]), k.choices);
    for (std::size_t i = 0; i < k.choices.size(); ++i)
      if (k.choices[i] == name) v = static_cast<T>(i);
  }
}

template <auto... Path>
std::string show(const Key& k, const Config& c) {
  const auto& v = member<Path...>(c);
  using T = std::remove_cvref_t<decltype(v)>;
  if constexpr (std::is_same_v<T, std::string>) {
    return "\"" + v + "\"";
  } else if constexpr (std::is_floating_point_v<T>) {
    return doc_number(v / k.notes.scale);
  } else if constexpr (std::is_enum_v<T>) {
    return "\"" + std::string(k.choices[static_cast<std::size_t>(v)]) + "\"";
  } else if constexpr (std::is_same_v<T, bool>) {
    if (k.type == KeyType::kChoice) return "\"" + std::string(k.choices[v ? 1 : 0]) + "\"";
    return v ? "true" : "false";
  } else {
    return fmt::format("{}", v);
  }
}

template <auto... Path>
constexpr Key number(std::string_view name, std::string_view unit, double min, double max,
                     std::string_view doc, KeyNotes notes = {}) {
  return Key{name,  KeyType::kNumber,      unit,          min, max, 0, 0, {}, doc,
             notes, &read_number<Path...>, &show<Path...>};
}

template <auto... Path>
constexpr Key integer(std::string_view name, std::string_view unit, std::int64_t min, std::int64_t max,
                      std::string_view doc, KeyNotes notes = {}) {
  return Key{name,  KeyType::kInteger,      unit,          0.0, 0.0, min, max, {}, doc,
             notes, &read_integer<Path...>, &show<Path...>};
}

template <auto... Path>
constexpr Key boolean(std::string_view name, std::string_view doc, KeyNotes notes = {}) {
  return Key{name,          KeyType::kBoolean, "", 0.0, 0.0, 0, 0, {}, doc, notes, &read_boolean<Path...>,
             &show<Path...>};
}

template <auto... Path>
constexpr Key string(std::string_view name, std::string_view doc, KeyNotes notes = {}) {
  return Key{name,          KeyType::kString, "", 0.0, 0.0, 0, 0, {}, doc, notes, &read_string<Path...>,
             &show<Path...>};
}

template <auto... Path>
constexpr Key choice(std::string_view name, std::span<const std::string_view> names, std::string_view doc,
                     KeyNotes notes = {}) {
  return Key{name,          KeyType::kChoice, "", 0.0, 0.0, 0, 0, names, doc, notes, &read_choice<Path...>,
             &show<Path...>};
}

// A number no member holds as written (the reader stores what it derives from it, e.g. a count of steps),
// read by `read`; the docs show notes.shown_default as its default.
constexpr Key custom_number(std::string_view name, std::string_view unit, double min, double max,
                            std::string_view doc, KeyNotes notes, KeyRead read) {
  return Key{name, KeyType::kNumber, unit, min, max, 0, 0, {}, doc, notes, read, nullptr};
}

// A list of numbers, each in [min, max], of `length` elements (0: the length is checked by `read`, said in
// notes.allowed), read by `read`; the docs show notes.shown_default as its default.
constexpr Key custom_numbers(std::string_view name, std::string_view unit, double min, double max,
                             std::int64_t length, std::string_view doc, KeyNotes notes, KeyRead read) {
  return Key{name, KeyType::kNumbers, unit, min, max, length, length, {}, doc, notes, read, nullptr};
}

// A key its table's reader reads itself (its range or value depends on another key): described here, read
// there.
constexpr Key custom(Key k, KeyRead read) {
  k.read = read;
  return k;
}

// A run of keys under one sub-heading of their table in the docs (KeyNotes::group): the group is named once,
// here, not in every key's notes.
template <std::size_t N>
constexpr std::array<Key, N> grouped(std::string_view group, const Key (&keys)[N]) {
  std::array<Key, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = keys[i];
    out[i].notes.group = group;
  }
  return out;
}

// One table of keys from its groups, in order.
template <std::size_t... N>
constexpr std::array<Key, (N + ...)> concat_keys(const std::array<Key, N>&... groups) {
  std::array<Key, (N + ...)> out{};
  std::size_t i = 0;
  ((std::copy(groups.begin(), groups.end(), out.begin() + i), i += N), ...);
  return out;
}

}  // namespace bikesim::config::schema_detail
