#pragma once
// The name tables of CiA 301 codes (EMCY error codes, SDO abort codes): one row per code, looked up by
// exact code.
#include <cstddef>

namespace bikesim::can::detail {

template <typename Code>
struct CodeName {
  Code code;
  const char* name;
};

// The name of `code` in `table`, or nullptr if the table has no row for it.
template <typename Code, std::size_t N>
constexpr const char* find_code_name(const CodeName<Code> (&table)[N], Code code) {
  for (const auto& row : table) {
    if (row.code == code) return row.name;
  }
  return nullptr;
}

}  // namespace bikesim::can::detail
