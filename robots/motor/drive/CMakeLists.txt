# The drive side of the motor bus: CiA 402 drive nodes as pure logic, and a first-order motor
# model so they can run without the sim (`drive_node --standalone`).
cleaning_library(motor_drive
  SOURCES object_dictionary.cpp device_control.cpp velocity_profile.cpp first_order_motor.cpp
          drive_config.cpp drive_node.cpp drive_set.cpp eds.cpp
  DEPS canopen fmt::fmt)
