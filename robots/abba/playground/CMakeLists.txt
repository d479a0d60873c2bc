# The `abba` playground (target abba_playground; the library already owns the name abba).
cleaning_executable(abba_playground SOURCES main.cpp DEPS abba_io CLI11::CLI11 spdlog::spdlog)
set_target_properties(abba_playground PROPERTIES OUTPUT_NAME abba)
