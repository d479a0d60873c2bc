cleaning_test(pal_unit_tests SOURCES health_test.cpp unit_test.cpp DEPS pal_unit LABEL unit NETNS)
