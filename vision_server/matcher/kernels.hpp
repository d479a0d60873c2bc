#pragma once
// The SAD kernels behind the engine. A kernel fills a block of the correlation
// surface from one sample plane (see planes.hpp), where the positions of the block are
// consecutive columns; every ISA gives exactly the values of the scalar one.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace cleaning::vision {

enum class Isa { kScalar, kSse2, kAvx2 };

std::string_view isa_name(Isa isa);
// Throws pal::Error for a name other than scalar, sse2, avx2.
Isa isa_from_name(std::string_view name);
bool isa_supported(Isa isa);  // by this CPU (__builtin_cpu_supports)
Isa best_isa();               // the fastest supported one

struct BlockArgs {
  const std::uint8_t* tmpl;  // size*size, row-major
  int size;                  // 8 or 16
  const std::uint8_t* img;   // plane pixel under template pixel (0,0) at block position (0,0)
  std::ptrdiff_t stride;     // plane row stride: one position down is one row
  int row_step;              // template row j is plane row j*row_step (the y magnification)
  int nx, ny;                // positions in the block
  std::uint16_t* out;        // out[b*out_stride + a*out_xstep] = SAD at block position (a, b)
  std::ptrdiff_t out_stride;
  int out_xstep;
};
// Plane rows must be readable kPlanePadding bytes past the last valid column.
inline constexpr int kPlanePadding = 64;

struct KernelSet {
  Isa isa;
  void (*block)(const BlockArgs&);
  // Index of the first smallest value (raster order), n >= 1.
  int (*argmin)(const std::uint16_t* values, int n);
};

// Throws pal::Error if the CPU lacks the ISA.
const KernelSet& kernels(Isa isa);

namespace detail {
void block_scalar(const BlockArgs& a);
int argmin_scalar(const std::uint16_t* v, int n);
void block_sse2(const BlockArgs& a);
int argmin_sse2(const std::uint16_t* v, int n);
void block_avx2(const BlockArgs& a);
int argmin_avx2(const std::uint16_t* v, int n);
}  // namespace detail

}  // namespace cleaning::vision
