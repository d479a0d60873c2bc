# The unit framework: command line, parameters, LCM, clock, periodic tasks, health.
cleaning_library(pal_unit
  SOURCES health.cpp unit.cpp
  DEPS pal_core pal_posix pal_lcm pal_simtime CLI11::CLI11)
target_compile_definitions(pal_unit PRIVATE CLEANING_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
