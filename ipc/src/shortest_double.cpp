#include "shortest_double.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace bikesim::ipc::detail {

namespace {

constexpr char kPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";
constexpr std::uint32_t kPow10[] = {1,      10,      100,      1000,      10000,
                                    100000, 1000000, 10000000, 100000000, 1000000000};

inline void put2(char* p, std::uint32_t v) { std::memcpy(p, kPairs + 2 * v, 2); }

// The digits of v < 10^9, no leading zeros; returns how many.
inline int put_up_to_9(char* d, std::uint32_t v) {
  int n = 1;
  while (n < 9 && v >= kPow10[n]) ++n;
  char* p = d + n;
  while (v >= 100) {
    p -= 2;
    put2(p, v % 100);
    v /= 100;
  }
  if (v >= 10) {
    put2(p - 2, v);
  } else {
    p[-1] = static_cast<char>('0' + v);
  }
  return n;
}

// Exactly 8 digits of v < 10^8, leading zeros included.
inline void put_8(char* d, std::uint32_t v) {
  const std::uint32_t hi = v / 10000, lo = v % 10000;
  put2(d, hi / 100);
  put2(d + 2, hi % 100);
  put2(d + 4, lo / 100);
  put2(d + 6, lo % 100);
}

// The decimal digits of a significand of at most 17 digits; returns how many.
inline int put_significand(char* d, std::uint64_t s) {
  if (s < 100000000) return put_up_to_9(d, static_cast<std::uint32_t>(s));
  const int n = put_up_to_9(d, static_cast<std::uint32_t>(s / 100000000));
  put_8(d + n, static_cast<std::uint32_t>(s % 100000000));
  return n + 8;
}

}  // namespace

char* to_chars_shortest(char* out, double value) noexcept {
  if (!std::isfinite(value) || value == 0.0) return std::to_chars(out, out + 32, value).ptr;
  const bool negative = std::signbit(value);
  const auto dec = fmt::detail::dragonbox::to_decimal(negative ? -value : value);
  if (dec.exponent > 0) return std::to_chars(out, out + 32, value).ptr;

  char digits[48] = {};
  const int n = put_significand(digits, dec.significand);
  const int e10 = dec.exponent + n - 1;  // value = d.ddd x 10^e10
  char buf[64] = {};
  char* p = buf;
  if (negative) *p++ = '-';
  if (e10 >= 0) {  // d.ddd or ddd (the exponent is <= 0: no zeros to append)
    const int integer_digits = e10 + 1;
    std::memcpy(p, digits, 24);
    p[integer_digits] = '.';
    std::memcpy(p + integer_digits + 1, digits + integer_digits, 24);
    p += n + (integer_digits < n ? 1 : 0);
  } else {
    const int zeros = -e10 - 1;  // 0.000ddd
    const int fixed_length = 2 + zeros + n;
    const int exponent = -e10;
    const int scientific_length = n + (n > 1 ? 1 : 0) + 2 + (exponent >= 100 ? 3 : 2);
    if (fixed_length <= scientific_length) {  // a tie goes to fixed, as in std::to_chars
      std::memcpy(p, "0.000000", 8);          // zeros <= 4 here
      std::memcpy(p + 2 + zeros, digits, 24);
      p += fixed_length;
    } else {
      *p++ = digits[0];
      if (n > 1) {
        *p++ = '.';
        std::memcpy(p, digits + 1, 24);
        p += n - 1;
      }
      *p++ = 'e';
      *p++ = '-';
      if (exponent >= 100) {
        *p++ = static_cast<char>('0' + exponent / 100);
        put2(p, static_cast<std::uint32_t>(exponent % 100));
      } else {
        put2(p, static_cast<std::uint32_t>(exponent));
      }
      p += 2;
    }
  }
  std::memcpy(out, buf, 32);
  return out + (p - buf);
}

}  // namespace bikesim::ipc::detail
