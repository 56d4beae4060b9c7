#pragma once
// The bit pattern of a double, for tests that compare results bit for bit.

#include <cstdint>
#include <cstring>

inline std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
