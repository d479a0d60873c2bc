# The run's recorder: every LCM message into an LCM log (lcm-logger's format), and in
# lockstep a participant, so the sim never runs ahead of the record.
cleaning_library(pal_recorder
  SOURCES recorder.cpp
  DEPS pal_core pal_lcm pal_simtime nlohmann_json::nlohmann_json)
cleaning_executable(lcm_recorder SOURCES main.cpp DEPS pal_recorder pal_posix CLI11::CLI11 spdlog::spdlog)
