cleaning_executable(unix_host SOURCES main.cpp DEPS pal_unit unix_host_radio)
