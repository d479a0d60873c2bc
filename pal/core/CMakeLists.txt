# pal core: what every platform shares (clock interface, periodic tasks, parameters, logging).
cleaning_library(pal_core
  SOURCES clock.cpp periodic.cpp params.cpp log.cpp
  DEPS yaml-cpp spdlog::spdlog fmt::fmt)
