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

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "eight_digits puts the first digit in the lowest byte");

namespace cellstress::io {
namespace {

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

// The eight decimal digits of v < 10^8 (leading zeros included) as ASCII,
// the first digit in the lowest byte: v is split into halves of four
// digits, pairs and single digits in the lanes of one 64-bit word, each
// division by 10^4, 100 and 10 a multiplication and a shift that is exact in
// that range (checked for every v < 10^8).
std::uint64_t eight_digits(std::uint32_t v) {
  const std::uint64_t high = (std::uint64_t{v} * 109951163) >> 40;  // v / 10^4
  const std::uint64_t fours = high | ((v - high * 10000) << 32);
  const std::uint64_t hundreds = ((fours * 10486) >> 20) & 0x0000007F0000007Full;
  const std::uint64_t pairs = hundreds | ((fours - hundreds * 100) << 16);
  const std::uint64_t tens = ((pairs * 103) >> 10) & 0x000F000F000F000Full;
  const std::uint64_t digits = tens | ((pairs - tens * 10) << 8);
  return digits + 0x3030303030303030ull;
}

// The n >= 1 decimal digits of v at `at`; may write up to 8 bytes past
// them (later digits overwrite those, the caller's room holds the rest).
void write_digits(char* at, std::uint64_t v, int n) {
  std::uint32_t groups[2];  // the last 8 and the 8 before, for n up to 24
  const int n_groups = (n - 1) / 8;
  for (int g = 0; g < n_groups; ++g) {
    groups[g] = static_cast<std::uint32_t>(v % 100000000u);
    v /= 100000000u;
  }
  const int leading = n - 8 * n_groups;  // 1 to 8 digits
  std::uint64_t text = eight_digits(static_cast<std::uint32_t>(v)) >> (8 * (8 - leading));
  std::memcpy(at, &text, 8);
  at += leading;
  for (int g = n_groups - 1; g >= 0; --g, at += 8) {
    text = eight_digits(groups[g]);
    std::memcpy(at, &text, 8);
  }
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
  // The digits as ASCII in registers: the last sixteen (zero-padded, the
  // first in the lowest byte) and, for 17 digits, the one before them.
  const std::uint64_t upper = digits / 100000000u;
  const auto top = static_cast<std::uint32_t>(upper / 100000000u);
  const auto middle = static_cast<std::uint32_t>(upper - std::uint64_t{top} * 100000000u);
  const auto low = static_cast<std::uint32_t>(digits - upper * 100000000u);
  const unsigned __int128 sixteen = eight_digits(middle) | (static_cast<unsigned __int128>(eight_digits(low)) << 64);
  const bool seventeen = n == 17;
  // text: the digits after the first (for 17 digits) or all of them.
  const unsigned __int128 text = seventeen ? sixteen : sixteen >> (8 * (16 - n));
  const char first = seventeen ? static_cast<char>('0' + top) : static_cast<char>(text);
  const auto put16 = [](char* at, unsigned __int128 bytes) { std::memcpy(at, &bytes, 16); };
  if (fixed_length <= scientific_length) {  // std::to_chars takes fixed on a tie
    if (exponent >= 0) {                    // an integer: digits, then at most 5 zeros
      if (x >= 0x1p53) return write_exact_integer(out, x, fixed_length);
      put16(out, text);  // n <= 16 below 2^53
      std::memcpy(out + n, "00000000", 8);
    } else if (scientific_exponent >= 0) {  // ddd.ddd
      char* at = out + seventeen;
      const int integer_digits = scientific_exponent + 1 - seventeen;  // of text: at most 15
      out[0] = first;
      put16(at, text);
      at[integer_digits] = '.';
      put16(at + integer_digits + 1, text >> (8 * integer_digits));
    } else {  // 0.ddd, 0.0ddd, 0.00ddd or 0.000ddd
      std::memcpy(out, "0.000", 5);
      char* at = out + (fixed_length - n);
      at[0] = first;
      put16(at + seventeen, text);
    }
    return out + fixed_length;
  }
  // d.ddde+XX
  out[0] = first;
  out[1] = '.';
  put16(out + 2, seventeen ? text : text >> 8);
  char* at = out + (n > 1 ? n + 1 : 1);
  int e = scientific_exponent;
  *at++ = 'e';
  *at++ = e < 0 ? '-' : '+';
  e = std::abs(e);
  if (e >= 100) {
    *at++ = static_cast<char>('0' + e / 100);
    e %= 100;
  }
  *at++ = static_cast<char>('0' + e / 10);
  *at++ = static_cast<char>('0' + e % 10);
  return at;
}

char* write_integer(char* out, std::int64_t v) {
  std::uint64_t magnitude = static_cast<std::uint64_t>(v);
  if (v < 0) {
    *out++ = '-';
    magnitude = 0 - magnitude;
  }
  if (magnitude < 10) {  // the flags, orders and coordination numbers
    *out = static_cast<char>('0' + magnitude);
    return out + 1;
  }
  const int n = count_digits(magnitude);
  write_digits(out, magnitude, n);
  return out + n;
}

}  // namespace cellstress::io
