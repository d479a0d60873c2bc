cleaning_test(pal_simtime_tests SOURCES lockstep_test.cpp DEPS pal_simtime LABEL unit NETNS)
