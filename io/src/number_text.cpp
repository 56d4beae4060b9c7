#include "cellstress/io/number_text.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>

// fmt's shortest-round-trip digit generation (Dragonbox), compiled into this
// file alone with its full table of powers of ten: a third fewer
// instructions than the compressed table of the shared library. Only the
// digits come from fmt; the spelling below is std::to_chars's, which fmt's
// own formatting does not follow (it writes 1e-4 as "0.0001" and 1e5 as
// "100000") and which is no faster than std::to_chars. (The build links
// fmt::fmt-header-only, which defines FMT_HEADER_ONLY.)
#define FMT_USE_FULL_CACHE_DRAGONBOX 1
#include <fmt/format.h>

namespace cellstress::io {
namespace {

constexpr char digit_pairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

int count_digits(std::uint64_t v) {
  static constexpr std::uint64_t powers_of_ten[] = {1ull,
                                                    10ull,
                                                    100ull,
                                                    1000ull,
                                                    10000ull,
                                                    100000ull,
                                                    1000000ull,
                                                    10000000ull,
                                                    100000000ull,
                                                    1000000000ull,
                                                    10000000000ull,
                                                    100000000000ull,
                                                    1000000000000ull,
                                                    10000000000000ull,
                                                    100000000000000ull,
                                                    1000000000000000ull,
                                                    10000000000000000ull,
                                                    100000000000000000ull,
                                                    1000000000000000000ull,
                                                    10000000000000000000ull};
  // floor(log10(v)) or one less, from the bit length (1233 / 4096 ~ log10 2);
  // v | 1 counts 0 as one digit and leaves the comparisons as they are.
  const int guess = ((64 - __builtin_clzll(v | 1)) * 1233) >> 12;
  return guess + ((v | 1) >= powers_of_ten[guess]);
}

void write_four_digits(char* at, std::uint32_t v) {
  std::memcpy(at, digit_pairs + 2 * (v / 100), 2);
  std::memcpy(at + 2, digit_pairs + 2 * (v % 100), 2);
}

// The n decimal digits of v (leading zeros if v is shorter), ending at `end`.
void write_digits_before(char* end, std::uint64_t v, int n) {
  for (; n >= 8; n -= 8) {
    const auto low = static_cast<std::uint32_t>(v % 100000000u);
    v /= 100000000u;
    end -= 8;
    write_four_digits(end, low / 10000);
    write_four_digits(end + 4, low % 10000);
  }
  auto rest = static_cast<std::uint32_t>(v);
  for (; n >= 2; n -= 2) {
    end -= 2;
    std::memcpy(end, digit_pairs + 2 * (rest % 100), 2);
    rest /= 100;
  }
  if (n == 1) *--end = static_cast<char>('0' + rest);
}

// An integer-valued double of more than 53 bits in fixed form: its exact
// digits, as std::to_chars writes it (not the shortest digits and zeros).
char* write_exact_integer(char* out, double x, int length) {
  auto v = static_cast<unsigned __int128>(x);  // x < 1e23 here
  char* end = out + length;
  for (char* at = end; v != 0; v /= 10) *--at = static_cast<char>('0' + static_cast<int>(v % 10));
  return end;
}

}  // namespace

char* write_shortest(char* out, double x) {
  if (std::isnan(x)) {
    std::memcpy(out, "nan", 3);
    return out + 3;
  }
  if (std::signbit(x)) {
    *out++ = '-';
    x = -x;
  }
  if (std::isinf(x)) {
    std::memcpy(out, "inf", 3);
    return out + 3;
  }
  if (x == 0) {
    *out = '0';
    return out + 1;
  }
  // x = digits * 10^exponent, digits without trailing zeros.
  const auto decimal = fmt::detail::dragonbox::to_decimal(x);
  const std::uint64_t digits = decimal.significand;
  const int exponent = decimal.exponent;
  const int n = count_digits(digits);
  const int scientific_exponent = exponent + n - 1;
  const int scientific_length = n + (n > 1) + (std::abs(scientific_exponent) >= 100 ? 5 : 4);
  const int fixed_length = exponent >= 0               ? n + exponent
                           : scientific_exponent >= 0 ? n + 1
                                                      : n + 1 - scientific_exponent;
  if (fixed_length <= scientific_length) {  // std::to_chars takes fixed on a tie
    if (exponent >= 0) {                    // an integer: digits, then zeros
      if (x >= 0x1p53) return write_exact_integer(out, x, fixed_length);
      write_digits_before(out + n, digits, n);
      std::memset(out + n, '0', static_cast<std::size_t>(exponent));
      return out + fixed_length;
    }
    if (scientific_exponent >= 0) {  // d.ddd: the digits, then the point moved in
      const int integer_digits = scientific_exponent + 1;
      write_digits_before(out + n + 1, digits, n);
      std::memmove(out, out + 1, static_cast<std::size_t>(integer_digits));
      out[integer_digits] = '.';
      return out + fixed_length;
    }
    std::memcpy(out, "0.000", 5);  // 0.000ddd: at most three zeros after the point here
    write_digits_before(out + fixed_length, digits, n);
    return out + fixed_length;
  }
  // d.ddde+XX: the digits one place right, the first moved before the point.
  write_digits_before(out + 1 + n, digits, n);
  out[0] = out[1];
  char* at = out + 1;
  if (n > 1) {
    out[1] = '.';
    at = out + 1 + n;
  }
  int e = scientific_exponent;
  *at++ = 'e';
  *at++ = e < 0 ? '-' : '+';
  e = std::abs(e);
  if (e >= 100) {
    *at++ = static_cast<char>('0' + e / 100);
    e %= 100;
  }
  std::memcpy(at, digit_pairs + 2 * e, 2);
  return at + 2;
}

char* write_integer(char* out, std::int64_t v) {
  std::uint64_t magnitude = static_cast<std::uint64_t>(v);
  if (v < 0) {
    *out++ = '-';
    magnitude = 0 - magnitude;
  }
  const int n = count_digits(magnitude);
  write_digits_before(out + n, magnitude, n);
  return out + n;
}

}  // namespace cellstress::io
