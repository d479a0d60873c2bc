# The ABBA paradigm: pure C++, no I/O, deterministic (ABBA-SPEC.md).
cleaning_library(abba
  SOURCES
    builtin_nodes.cpp
    derive.cpp
    learnt_state.cpp
    network.cpp
    realtime_runner.cpp
    registry.cpp
    selection.cpp
    spec.cpp
    spreading.cpp
  DEPS Threads::Threads)
