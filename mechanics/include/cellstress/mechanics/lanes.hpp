#pragma once
// The lane types the pair formulas are written for: double (one pair) or
// Vec4 (four pairs, one per lane of a GCC/Clang vector). Every formula on
// them is branch-free, so each lane does the scalar arithmetic and gets its
// bits.

#include <cmath>

// CELLSTRESS_X86_LANES: 1 where the lanes use x86 builtins (SSE2 square
// roots; the engine's hot loops also get an AVX2 clone), 0 for the portable
// path of GCC vector extensions and std::sqrt only: on other processors, or
// when CELLSTRESS_PORTABLE_SIMD is defined (the CMake option of that name).
// Both give the same bits: no FMA, and the square root is correctly rounded.
#if defined(CELLSTRESS_PORTABLE_SIMD) || !(defined(__x86_64__) || defined(__i386__))
#define CELLSTRESS_X86_LANES 0
#else
#define CELLSTRESS_X86_LANES 1
#endif

namespace cellstress::mechanics {

// Four doubles, one pair per lane: the lane type of the engine's batches.
using Vec4 = double __attribute__((vector_size(32)));

// root = sqrt(v), lane by lane. (Through a reference: a function returning
// a Vec4 by value has another ABI with AVX than without.)
inline void square_root(double v, double& root) { root = std::sqrt(v); }

#if CELLSTRESS_X86_LANES
// Two SSE2 square roots (baseline x86-64), correctly rounded as std::sqrt
// is, without its errno.
[[gnu::always_inline]] inline void square_root(const Vec4& v, Vec4& root) {
  using Vec2 = double __attribute__((vector_size(16)));
  const Vec2 low = __builtin_ia32_sqrtpd(Vec2{v[0], v[1]}), high = __builtin_ia32_sqrtpd(Vec2{v[2], v[3]});
  root = Vec4{low[0], low[1], high[0], high[1]};
}
#else
// One std::sqrt per lane: the same correctly rounded result.
[[gnu::always_inline]] inline void square_root(const Vec4& v, Vec4& root) {
  root = Vec4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])};
}
#endif

}  // namespace cellstress::mechanics
