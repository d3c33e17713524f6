#include "shortest_double.hpp"

#include <fmt/format.h>

#include <bit>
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

constexpr std::uint64_t kPow10[] = {1ULL,
                                    10ULL,
                                    100ULL,
                                    1000ULL,
                                    10000ULL,
                                    100000ULL,
                                    1000000ULL,
                                    10000000ULL,
                                    100000000ULL,
                                    1000000000ULL,
                                    10000000000ULL,
                                    100000000000ULL,
                                    1000000000000ULL,
                                    10000000000000ULL,
                                    100000000000000ULL,
                                    1000000000000000ULL,
                                    10000000000000000ULL,
                                    100000000000000000ULL};

inline void put2(char* p, std::uint32_t v) { std::memcpy(p, kPairs + 2 * v, 2); }

// How many decimal digits s has (1 <= s < 10^17): log10(2) ~ 1233 / 4096 gives the count from the bit width
// to within one, and one comparison settles it.
inline int digit_count(std::uint64_t s) {
  const int t = (static_cast<int>(std::bit_width(s)) * 1233) >> 12;
  return t + (s >= kPow10[t] ? 1 : 0);
}

// Exactly m digits (1..9) of v < 10^m at d, from the last pair to the first.
inline void put_digits(char* d, std::uint32_t v, int m) {
  char* p = d + m;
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
}

// Exactly 8 digits of v < 10^8, leading zeros included.
inline void put_8(char* d, std::uint32_t v) {
  const std::uint32_t hi = v / 10000, lo = v % 10000;
  put2(d, hi / 100);
  put2(d + 2, hi % 100);
  put2(d + 4, lo / 100);
  put2(d + 6, lo % 100);
}

// The n digits of a significand s (n = digit_count(s) <= 17) at d.
inline void put_significand(char* d, std::uint64_t s, int n) {
  if (n <= 8) {
    put_digits(d, static_cast<std::uint32_t>(s), n);
    return;
  }
  const std::uint64_t hi = s / 100000000;
  put_digits(d, static_cast<std::uint32_t>(hi), n - 8);
  put_8(d + n - 8, static_cast<std::uint32_t>(s - hi * 100000000));
}

// d.ddde-XX (the exponent is negative here: positive ones go to std::to_chars); at most 24 characters.
char* put_scientific(char* p, std::uint64_t significand, int n, int exponent) {
  put_significand(p + 1, significand, n);  // one place right: the first digit moves left of the point
  p[0] = p[1];
  if (n > 1) {
    p[1] = '.';
    p += n + 1;
  } else {
    p += 1;
  }
  *p++ = 'e';
  *p++ = '-';
  if (exponent >= 100) {
    *p++ = static_cast<char>('0' + exponent / 100);
    put2(p, static_cast<std::uint32_t>(exponent % 100));
  } else {
    put2(p, static_cast<std::uint32_t>(exponent));
  }
  return p + 2;
}

}  // namespace

// The digits are written where they end up (no intermediate buffer): with the digit count known first, the
// layout (d.ddd, 0.000ddd or d.ddde-XX) is chosen before a digit is written.
char* to_chars_shortest(char* out, double value) noexcept {
  if (!std::isfinite(value) || value == 0.0) return std::to_chars(out, out + 32, value).ptr;
  const bool negative = std::signbit(value);
  const auto dec = fmt::detail::dragonbox::to_decimal(negative ? -value : value);
  if (dec.exponent > 0) return std::to_chars(out, out + 32, value).ptr;

  char* p = out;
  *p = '-';
  p += negative ? 1 : 0;
  const int n = digit_count(dec.significand);
  const int e10 = dec.exponent + n - 1;  // value = d.ddd x 10^e10
  if (e10 >= 0) {                        // ddd.ddd or ddd (the exponent is <= 0: no zeros to append)
    const int integer_digits = e10 + 1;
    if (integer_digits == n) {
      put_significand(p, dec.significand, n);
      return p + n;
    }
    put_significand(p + 1, dec.significand, n);  // the integer digits move one place left, before the point
    for (int i = 0; i < integer_digits; ++i) p[i] = p[i + 1];
    p[integer_digits] = '.';
    return p + n + 1;
  }
  const int zeros = -e10 - 1;  // 0.000ddd
  const int fixed_length = 2 + zeros + n;
  const int exponent = -e10;
  const int scientific_length = n + (n > 1 ? 1 : 0) + 2 + (exponent >= 100 ? 3 : 2);
  if (fixed_length > scientific_length) return put_scientific(p, dec.significand, n, exponent);
  std::memcpy(p, "0.000000", 8);  // a tie goes to fixed, as in std::to_chars; zeros <= 4 here
  put_significand(p + 2 + zeros, dec.significand, n);
  return p + fixed_length;
}

}  // namespace bikesim::ipc::detail
