// SSE2 kernels (x86-64 baseline, so no target attribute is needed).
//  16x16: one psadbw per template row; two positions reduced together.
//  8x8:   a 16-byte load of a row against [T_j, T_j] gives the row's SAD at x and x+8
//         in one psadbw, so positions are done in pairs (x, x+8) with no reduction.
#include <emmintrin.h>

#include "vision_server/matcher/kernels.hpp"

namespace cleaning::vision::detail {
namespace {

inline __m128i load(const std::uint8_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }

// SAD of a 16x16 template at one position: 2 qwords of partial sums.
inline __m128i sad16_at(const __m128i* t, const std::uint8_t* p, std::ptrdiff_t rs) {
  __m128i acc = _mm_sad_epu8(load(p), t[0]);
  #pragma GCC unroll 16
  for (int j = 1; j < 16; ++j) acc = _mm_add_epi64(acc, _mm_sad_epu8(load(p + j * rs), t[j]));
  return acc;
}

void block16(const BlockArgs& a) {
  __m128i t[16];
  #pragma GCC unroll 16
  for (int j = 0; j < 16; ++j) t[j] = load(a.tmpl + 16 * j);
  const std::ptrdiff_t rs = a.stride * a.row_step;
  for (int b = 0; b < a.ny; ++b) {
    const std::uint8_t* row = a.img + b * a.stride;
    std::uint16_t* out = a.out + b * a.out_stride;
    int x = 0;
    for (; x + 2 <= a.nx; x += 2) {
      const __m128i s0 = sad16_at(t, row + x, rs);
      const __m128i s1 = sad16_at(t, row + x + 1, rs);
      // s0 | s1<<32 holds both positions' partial sums; adding the two qwords finishes both.
      const __m128i ab = _mm_or_si128(s0, _mm_slli_epi64(s1, 32));
      const __m128i sum = _mm_add_epi32(ab, _mm_shuffle_epi32(ab, 0x4E));
      out[x * a.out_xstep] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(sum));
      out[(x + 1) * a.out_xstep] = static_cast<std::uint16_t>(_mm_extract_epi16(sum, 2));
    }
    if (x < a.nx) {
      const __m128i s0 = sad16_at(t, row + x, rs);
      const __m128i sum = _mm_add_epi32(s0, _mm_shuffle_epi32(s0, 0x4E));
      out[x * a.out_xstep] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(sum));
    }
  }
}

void block8(const BlockArgs& a) {
  __m128i t[8];
  #pragma GCC unroll 16
  for (int j = 0; j < 8; ++j) t[j] = _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(a.tmpl + 8 * j)),
                                                        _mm_loadl_epi64(reinterpret_cast<const __m128i*>(a.tmpl + 8 * j)));
  const std::ptrdiff_t rs = a.stride * a.row_step;
  for (int b = 0; b < a.ny; ++b) {
    const std::uint8_t* row = a.img + b * a.stride;
    std::uint16_t* out = a.out + b * a.out_stride;
    for (int base = 0; base < a.nx; base += 16) {
      const int pairs = a.nx - base < 8 ? a.nx - base : 8;
      for (int k = 0; k < pairs; ++k) {
        const int x = base + k;
        const std::uint8_t* p = row + x;
        __m128i acc = _mm_sad_epu8(load(p), t[0]);
        #pragma GCC unroll 16
        for (int j = 1; j < 8; ++j) acc = _mm_add_epi64(acc, _mm_sad_epu8(load(p + j * rs), t[j]));
        out[x * a.out_xstep] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(acc));
        if (x + 8 < a.nx) out[(x + 8) * a.out_xstep] = static_cast<std::uint16_t>(_mm_extract_epi16(acc, 4));
      }
    }
  }
}

}  // namespace

void block_sse2(const BlockArgs& a) {
  if (a.size == 16)
    block16(a);
  else
    block8(a);
}

int argmin_sse2(const std::uint16_t* v, int n) {
  // SSE2 has only a signed 16-bit min: flip the sign bit to order unsigned values.
  const __m128i flip = _mm_set1_epi16(static_cast<short>(0x8000));
  int i = 0;
  unsigned best = 0xFFFF;
  if (n >= 8) {
    __m128i m = _mm_xor_si128(load(reinterpret_cast<const std::uint8_t*>(v)), flip);
    for (i = 8; i + 8 <= n; i += 8) m = _mm_min_epi16(m, _mm_xor_si128(load(reinterpret_cast<const std::uint8_t*>(v + i)), flip));
    m = _mm_min_epi16(m, _mm_shuffle_epi32(m, 0x4E));
    m = _mm_min_epi16(m, _mm_shuffle_epi32(m, 0xB1));
    m = _mm_min_epi16(m, _mm_shufflelo_epi16(m, 0xB1));
    best = static_cast<unsigned>(_mm_extract_epi16(m, 0)) ^ 0x8000u;
  }
  for (int k = i; k < n; ++k)
    if (v[k] < best) best = v[k];
  const __m128i want = _mm_set1_epi16(static_cast<short>(best));
  int k = 0;
  for (; k + 8 <= n; k += 8) {
    const int mask = _mm_movemask_epi8(_mm_cmpeq_epi16(load(reinterpret_cast<const std::uint8_t*>(v + k)), want));
    if (mask) return k + __builtin_ctz(static_cast<unsigned>(mask)) / 2;
  }
  for (; k < n; ++k)
    if (v[k] == best) return k;
  return 0;  // unreachable: best is one of the values
}

}  // namespace cleaning::vision::detail
