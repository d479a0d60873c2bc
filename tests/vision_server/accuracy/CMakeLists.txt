# Accuracy of the vision server's sensing on real sim images (sim_world in-process).
cleaning_library(vision_sim_scenes SOURCES sim_scenes.cpp truth.cpp DEPS sim_world vision_server_core fmt::fmt)
target_compile_definitions(vision_sim_scenes PRIVATE CLEANING_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The free-space calibration from sim images of bare carpet (scripts/calibrate-vision).
cleaning_executable(vision_sim_calibrate SOURCES calibrate_sim.cpp DEPS vision_sim_scenes pal_core CLI11::CLI11)
target_compile_definitions(vision_sim_calibrate PRIVATE CLEANING_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
cleaning_test(vision_accuracy_tests
  SOURCES free_space_accuracy_test.cpp litter_accuracy_test.cpp flo_accuracy_test.cpp
  DEPS vision_sim_scenes
  LABEL unit
  TIMEOUT 600)
