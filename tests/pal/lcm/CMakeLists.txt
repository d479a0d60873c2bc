cleaning_test(pal_lcm_tests SOURCES node_test.cpp DEPS pal_lcm LABEL unit NETNS)
