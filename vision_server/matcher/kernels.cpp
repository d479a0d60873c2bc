#include "vision_server/matcher/kernels.hpp"

#include "pal/core/error.hpp"

namespace cleaning::vision {

std::string_view isa_name(Isa isa) {
  switch (isa) {
    case Isa::kScalar: return "scalar";
    case Isa::kSse2: return "sse2";
    case Isa::kAvx2: return "avx2";
  }
  return "?";
}

Isa isa_from_name(std::string_view name) {
  for (Isa i : {Isa::kScalar, Isa::kSse2, Isa::kAvx2})
    if (isa_name(i) == name) return i;
  throw pal::Error("matcher ISA '{}': expected scalar, sse2 or avx2", name);
}

bool isa_supported(Isa isa) {
  switch (isa) {
    case Isa::kScalar: return true;
    case Isa::kSse2: return __builtin_cpu_supports("sse2");
    case Isa::kAvx2: return __builtin_cpu_supports("avx2");
  }
  return false;
}

Isa best_isa() {
  if (isa_supported(Isa::kAvx2)) return Isa::kAvx2;
  if (isa_supported(Isa::kSse2)) return Isa::kSse2;
  return Isa::kScalar;
}

const KernelSet& kernels(Isa isa) {
  static const KernelSet scalar{Isa::kScalar, detail::block_scalar, detail::argmin_scalar};
  static const KernelSet sse2{Isa::kSse2, detail::block_sse2, detail::argmin_sse2};
  static const KernelSet avx2{Isa::kAvx2, detail::block_avx2, detail::argmin_avx2};
  if (!isa_supported(isa)) throw pal::Error("matcher ISA {}: not supported by this CPU", isa_name(isa));
  switch (isa) {
    case Isa::kScalar: return scalar;
    case Isa::kSse2: return sse2;
    case Isa::kAvx2: return avx2;
  }
  return scalar;
}

}  // namespace cleaning::vision
