# The POSIX platform: wall clock on CLOCK_MONOTONIC, stop signals, the real-time flavour.
cleaning_library(pal_posix
  SOURCES wall_clock.cpp signals.cpp realtime.cpp
  DEPS pal_core Threads::Threads)
