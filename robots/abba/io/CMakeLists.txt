# ABBA around the core: YAML networks, learnt state, scripts, JSONL traces, Graphviz.
cleaning_library(abba_io
  SOURCES
    dot_writer.cpp
    learnt_yaml.cpp
    load_error.cpp
    network_yaml.cpp
    script_yaml.cpp
    trace_writer.cpp
    yaml_util.cpp
  DEPS abba yaml-cpp fmt::fmt)
