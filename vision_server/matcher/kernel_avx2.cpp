// AVX2 kernels, compiled with target attributes so that the library needs no -mavx2
// and runs anywhere; kernels() only hands them out when the CPU has AVX2.
//  16x16: a ymm holds template rows 2k and 2k+1, so one vpsadbw covers two rows;
//         four positions are reduced together (shift/or/unpack, no horizontal adds).
//  8x8:   a ymm holds image rows 2k and 2k+1 at x, 16 bytes each, against
//         [T_2k, T_2k, T_2k+1, T_2k+1]: the SADs at x and x+8 of both rows at once.
#include <immintrin.h>

#include "vision_server/matcher/kernels.hpp"

#define CLEANING_AVX2 __attribute__((target("avx2")))

namespace cleaning::vision::detail {
namespace {

CLEANING_AVX2 inline __m256i load2(const std::uint8_t* lo, const std::uint8_t* hi) {
  return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(lo))),
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(hi)), 1);
}

// Partial sums (4 qwords) of a 16x16 template at one position.
CLEANING_AVX2 inline __m256i sad16_at(const __m256i* t, const std::uint8_t* p, std::ptrdiff_t rs) {
  __m256i acc = _mm256_sad_epu8(load2(p, p + rs), t[0]);
  #pragma GCC unroll 16
  for (int k = 1; k < 8; ++k) acc = _mm256_add_epi64(acc, _mm256_sad_epu8(load2(p + 2 * k * rs, p + (2 * k + 1) * rs), t[k]));
  return acc;
}

CLEANING_AVX2 inline unsigned reduce1(__m256i a) {
  const __m128i s = _mm_add_epi64(_mm256_castsi256_si128(a), _mm256_extracti128_si256(a, 1));
  return static_cast<unsigned>(_mm_cvtsi128_si32(_mm_add_epi64(s, _mm_unpackhi_epi64(s, s))));
}

CLEANING_AVX2 void block16(const BlockArgs& a) {
  __m256i t[8];
  #pragma GCC unroll 16
  for (int k = 0; k < 8; ++k) t[k] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a.tmpl + 32 * k));
  const std::ptrdiff_t rs = a.stride * a.row_step;
  for (int b = 0; b < a.ny; ++b) {
    const std::uint8_t* row = a.img + b * a.stride;
    std::uint16_t* out = a.out + b * a.out_stride;
    int x = 0;
    for (; x + 4 <= a.nx; x += 4) {
      const __m256i s0 = sad16_at(t, row + x, rs);
      const __m256i s1 = sad16_at(t, row + x + 1, rs);
      const __m256i s2 = sad16_at(t, row + x + 2, rs);
      const __m256i s3 = sad16_at(t, row + x + 3, rs);
      // Each qword sum is < 2^16, so two positions share a qword (low and high dword).
      const __m256i ab = _mm256_or_si256(s0, _mm256_slli_epi64(s1, 32));
      const __m256i cd = _mm256_or_si256(s2, _mm256_slli_epi64(s3, 32));
      const __m256i s = _mm256_add_epi32(_mm256_unpacklo_epi64(ab, cd), _mm256_unpackhi_epi64(ab, cd));
      const __m128i r = _mm_add_epi32(_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1));
      if (a.out_xstep == 1) {
        _mm_storel_epi64(reinterpret_cast<__m128i*>(out + x), _mm_packus_epi32(r, r));
      } else {
        out[x * a.out_xstep] = static_cast<std::uint16_t>(_mm_extract_epi32(r, 0));
        out[(x + 1) * a.out_xstep] = static_cast<std::uint16_t>(_mm_extract_epi32(r, 1));
        out[(x + 2) * a.out_xstep] = static_cast<std::uint16_t>(_mm_extract_epi32(r, 2));
        out[(x + 3) * a.out_xstep] = static_cast<std::uint16_t>(_mm_extract_epi32(r, 3));
      }
    }
    for (; x < a.nx; ++x) out[x * a.out_xstep] = static_cast<std::uint16_t>(reduce1(sad16_at(t, row + x, rs)));
  }
}

CLEANING_AVX2 void block8(const BlockArgs& a) {
  __m256i t[4];
  #pragma GCC unroll 16
  for (int k = 0; k < 4; ++k) {
    const __m128i r0 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(a.tmpl + 16 * k));
    const __m128i r1 = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(a.tmpl + 16 * k + 8));
    t[k] = _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_unpacklo_epi64(r0, r0)), _mm_unpacklo_epi64(r1, r1), 1);
  }
  const std::ptrdiff_t rs = a.stride * a.row_step;
  for (int b = 0; b < a.ny; ++b) {
    const std::uint8_t* row = a.img + b * a.stride;
    std::uint16_t* out = a.out + b * a.out_stride;
    for (int base = 0; base < a.nx; base += 16) {
      const int pairs = a.nx - base < 8 ? a.nx - base : 8;
      for (int k = 0; k < pairs; ++k) {
        const int x = base + k;
        const std::uint8_t* p = row + x;
        __m256i acc = _mm256_sad_epu8(load2(p, p + rs), t[0]);
        #pragma GCC unroll 16
        for (int q = 1; q < 4; ++q) acc = _mm256_add_epi64(acc, _mm256_sad_epu8(load2(p + 2 * q * rs, p + (2 * q + 1) * rs), t[q]));
        // qword 0/2: rows at x; qword 1/3: rows at x+8.
        const __m128i s = _mm_add_epi64(_mm256_castsi256_si128(acc), _mm256_extracti128_si256(acc, 1));
        out[x * a.out_xstep] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(s));
        if (x + 8 < a.nx) out[(x + 8) * a.out_xstep] = static_cast<std::uint16_t>(_mm_extract_epi16(s, 4));
      }
    }
  }
}

}  // namespace

CLEANING_AVX2 void block_avx2(const BlockArgs& a) {
  if (a.size == 16)
    block16(a);
  else
    block8(a);
}

CLEANING_AVX2 int argmin_avx2(const std::uint16_t* v, int n) {
  int i = 0;
  unsigned best = 0xFFFF;
  if (n >= 16) {
    __m256i m = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v));
    for (i = 16; i + 16 <= n; i += 16) m = _mm256_min_epu16(m, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v + i)));
    __m128i h = _mm_min_epu16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
    best = static_cast<unsigned>(_mm_cvtsi128_si32(_mm_minpos_epu16(h))) & 0xFFFFu;
  }
  for (int k = i; k < n; ++k)
    if (v[k] < best) best = v[k];
  const __m256i want = _mm256_set1_epi16(static_cast<short>(best));
  int k = 0;
  for (; k + 16 <= n; k += 16) {
    const unsigned mask = static_cast<unsigned>(
        _mm256_movemask_epi8(_mm256_cmpeq_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(v + k)), want)));
    if (mask) return k + __builtin_ctz(mask) / 2;
  }
  for (; k < n; ++k)
    if (v[k] == best) return k;
  return 0;  // unreachable: best is one of the values
}

}  // namespace cleaning::vision::detail
