#pragma once
// Eight lanes at a time in GCC's vector extensions, for per-pixel and per-sample loops (the
// structured-light model, the rasteriser's resolve, the costmap's footprint test): two SSE
// registers on baseline x86-64, one AVX2 register in a function marked COPILOT_AVX2_CLONE
// (stack/core/cpu_dispatch.h), the CPU choosing at load time; NEON registers on ARM. Comparisons
// give lane masks (-1 / 0) and `mask ? a : b` selects per lane, so feature switches become
// selects, not branches. Table lookups are per lane (scalar loads).
//
// The 32-byte vectors pass only between inlined functions of the including file, compiled for
// the baseline and for AVX2 alike: no ABI is crossed, so GCC's ABI note is silenced for it.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <cstdint>
#include <cstring>

namespace copilot::simd8 {

constexpr int kLanes = 8;
using VF = float __attribute__((vector_size(32)));
using VI = std::int32_t __attribute__((vector_size(32)));
using VU = std::uint32_t __attribute__((vector_size(32)));
using VB = std::uint8_t __attribute__((vector_size(8)));
using VS = std::uint16_t __attribute__((vector_size(16)));

template <class V, class T>
[[gnu::always_inline]] inline V load(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V, class T>
[[gnu::always_inline]] inline void store(T* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}
[[gnu::always_inline]] inline VI load_bytes(const std::uint8_t* p) { return __builtin_convertvector(load<VB>(p), VI); }
[[gnu::always_inline]] inline VF vmin(VF a, VF b) { return a < b ? a : b; }
[[gnu::always_inline]] inline VF vmax(VF a, VF b) { return a > b ? a : b; }
[[gnu::always_inline]] inline VF vabs(VF a) { return vmax(a, -a); }
[[gnu::always_inline]] inline VF to_float(VI v) { return __builtin_convertvector(v, VF); }
[[gnu::always_inline]] inline VI to_int(VF v) { return __builtin_convertvector(v, VI); }  // truncates towards 0

}  // namespace copilot::simd8
