# vision_bench: the template-matching benchmark (our ISAs against OpenCV matchTemplate).
# Run: build/bench/vision_bench --benchmark_out=vision_bench.json --benchmark_out_format=json
cleaning_benchmark(vision_bench
  SOURCES matcher_bench.cpp
  DEPS vision_matcher ${OpenCV_LIBS})
