# What every robot controller shares: the motor bus joined to the unit's loop.
cleaning_library(robot_base SOURCES motor_bus.cpp DEPS pal_unit pal_can motor_master lcmtypes)
