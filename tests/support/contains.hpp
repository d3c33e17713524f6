#pragma once
// Whether a message, a log or an output holds a text: what most tests check of a program's words.
#include <string>

namespace bikesim::test {

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace bikesim::test
