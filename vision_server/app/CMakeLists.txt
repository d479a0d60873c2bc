cleaning_executable(vision_server SOURCES main.cpp DEPS pal_unit)
