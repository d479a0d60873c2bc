# `drive_node`: one robot's CiA 402 drives on its CAN bus, wheels from the sim or models.
cleaning_library(drive_node_app SOURCES sync_gate.cpp sim_hardware.cpp tick_closer.cpp DEPS pal_can motor_drive lcmtypes)
cleaning_executable(drive_node SOURCES main.cpp DEPS drive_node_app pal_unit)
