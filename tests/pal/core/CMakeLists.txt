cleaning_test(pal_core_tests SOURCES periodic_test.cpp params_test.cpp clock_test.cpp DEPS pal_core pal_posix LABEL unit)
