# sim_bench: the simulated lab headless, both robots, sensors at 100 Hz, camera at 30 Hz.
# Run: build/bench/sim_bench  (the rtf counter is sim seconds per wall second)
cleaning_benchmark(sim_bench
  SOURCES sim_bench.cpp
  DEPS sim_world)
target_compile_definitions(sim_bench PRIVATE CLEANING_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
