#pragma once
// The shape of a JSON output for tests that pin a format: every key, nested ones as "outer.inner", with the
// kind of its value. Comparing it with the expected map fails when a key goes missing, is renamed, is added
// or changes its kind.
#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace bikesim::test {

using JsonShape = std::map<std::string, std::string>;

// "unsigned" (an integer >= 0 as parsed), "integer", "double" (also null: a NaN double prints as null),
// "string", "boolean", "array"; objects are walked.
inline void add_json_shape(const nlohmann::json& j, const std::string& prefix, JsonShape& out) {
  using T = nlohmann::json::value_t;
  for (const auto& [key, value] : j.items()) {
    const std::string path = prefix + key;
    switch (value.type()) {
      case T::object: add_json_shape(value, path + ".", out); continue;
      case T::number_unsigned: out[path] = "unsigned"; continue;
      case T::number_integer: out[path] = "integer"; continue;
      case T::number_float:
      case T::null: out[path] = "double"; continue;
      case T::string: out[path] = "string"; continue;
      case T::boolean: out[path] = "boolean"; continue;
      case T::array: out[path] = "array"; continue;
      default: out[path] = "other"; continue;
    }
  }
}

inline JsonShape json_shape(const nlohmann::json& j) {
  JsonShape out;
  add_json_shape(j, "", out);
  return out;
}

}  // namespace bikesim::test
