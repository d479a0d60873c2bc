cleaning_executable(vision_server SOURCES main.cpp DEPS vision_server_core pal_unit)
