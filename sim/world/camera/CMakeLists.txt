# Joh's camera: the pinhole-with-distortion model (shared with anything that needs the
# image-to-floor transform) and an OpenCV renderer of a scene snapshot.
cleaning_library(sim_camera
  SOURCES camera_model.cpp marker.cpp renderer.cpp
  DEPS Eigen3::Eigen ${OpenCV_LIBS})
# The per-pixel loops want the vectoriser (-O3); the rest of the tree keeps its flags.
set_source_files_properties(renderer.cpp PROPERTIES COMPILE_OPTIONS "-O3")
