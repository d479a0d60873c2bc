# vision_matcher: the MEP-style SAD template tracking engine (scalar, SSE2, AVX2 chosen
# at run time; the AVX2 code uses target attributes, so no -mavx2 for the whole library).
cleaning_library(vision_matcher
  SOURCES image.cpp template.cpp kernels.cpp kernel_scalar.cpp kernel_sse2.cpp kernel_avx2.cpp
          planes.cpp engine.cpp
  DEPS pal_core ${OpenCV_LIBS})
