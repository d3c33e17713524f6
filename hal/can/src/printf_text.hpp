#pragma once
// printf-style text of CanRig's lifecycle errors and fault descriptions (never on the RT thread: it
// allocates).
#include <cstdarg>
#include <cstdio>
#include <string>

namespace bikesim::can::detail {

// At most 319 bytes; a longer text is cut.
__attribute__((format(printf, 1, 0))) inline std::string vprintf_text(const char* fmt, va_list ap) {
  char buf[320];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  return buf;
}

}  // namespace bikesim::can::detail
