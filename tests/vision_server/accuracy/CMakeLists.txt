# Accuracy of the vision server's sensing on real sim images (sim_world in-process).
cleaning_library(vision_sim_scenes SOURCES sim_scenes.cpp DEPS sim_world vision_sensing fmt::fmt)
cleaning_executable(vision_probe SOURCES probe.cpp DEPS vision_sim_scenes)
