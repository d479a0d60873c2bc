# vision_server_core: the vision server's request handling and per-frame pipeline as
# pure logic (LCM message structs in and out, no bus), so tests drive it directly.
cleaning_library(vision_server_core
  SOURCES template_service.cpp top_marker.cpp marker_finder.cpp flo_track.cpp pipeline.cpp calibrator.cpp texture.cpp
  DEPS vision_sensing vision_matcher lcmtypes pal_core fmt::fmt Eigen3::Eigen ${OpenCV_LIBS})
