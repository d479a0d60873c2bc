cleaning_executable(drive_node SOURCES main.cpp DEPS pal_unit)
