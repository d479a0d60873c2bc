cleaning_executable(flo SOURCES main.cpp DEPS pal_unit robot_base)
