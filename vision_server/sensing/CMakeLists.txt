# vision_sensing: the visual behaviours' sensing on top of vision_matcher: the camera
# model, free floor space, the interest operator, and tracking Flo (template network, pose).
cleaning_library(vision_sensing
  SOURCES camera_model.cpp polynomial2d.cpp carpet_grid.cpp free_space.cpp interest_operator.cpp
          marker_model.cpp template_network.cpp flo_tracker.cpp
  DEPS vision_matcher pal_core Eigen3::Eigen yaml-cpp ${OpenCV_LIBS})
