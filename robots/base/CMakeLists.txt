# What every robot controller shares: the motor bus joined to the unit's loop, and
# acknowledge-and-retry for announcements over the radio (robot_radio, pure logic).
cleaning_library(robot_base SOURCES motor_bus.cpp DEPS pal_unit pal_can motor_master lcmtypes)
cleaning_library(robot_radio SOURCES reliable_radio.cpp DEPS lcmtypes)
