# canbus: watch, feed and measure a CAN bus over any pal_can backend.
cleaning_executable(canbus SOURCES main.cpp commands.cpp DEPS pal_can CLI11::CLI11 fmt::fmt)
