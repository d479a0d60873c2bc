# Unit tests of robots/abba (GoogleTest, label unit), and the dense reference
# implementation they use as an oracle (also the benchmark's baseline).
cleaning_library(abba_dense_reference SOURCES dense_reference.cpp DEPS abba)
cleaning_test(abba_tests
  SOURCES
    test_learning.cpp
    test_networks.cpp
    test_oracle.cpp
    test_playground.cpp
    test_rules.cpp
    test_runtime.cpp
    test_yaml.cpp
  DEPS abba abba_io abba_dense_reference yaml-cpp
  LABEL unit
  TIMEOUT 120)
add_dependencies(abba_tests abba_playground)
add_subdirectory(lcm)
