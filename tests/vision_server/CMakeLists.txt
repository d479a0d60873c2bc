# Unit tests of the vision server's libraries (label unit).
cleaning_test(vision_matcher_tests
  SOURCES matcher_test.cpp
  DEPS vision_matcher
  LABEL unit)

cleaning_test(vision_sensing_tests
  SOURCES synthetic.cpp camera_model_test.cpp free_space_test.cpp interest_operator_test.cpp flo_tracker_test.cpp
  DEPS vision_sensing
  LABEL unit)

add_subdirectory(accuracy)
add_subdirectory(app)
