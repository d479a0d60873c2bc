# ABBA: core (the paradigm, pure C++), io (YAML, traces, DOT), playground (the `abba` tool).
cleaning_add_subdirectories()
