cleaning_test(pal_recorder_tests SOURCES recorder_test.cpp DEPS pal_recorder LABEL unit NETNS)
