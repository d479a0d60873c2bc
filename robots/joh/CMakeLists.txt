cleaning_executable(joh SOURCES main.cpp DEPS pal_unit robot_base)
