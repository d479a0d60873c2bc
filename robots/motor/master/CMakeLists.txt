# The motor master used by the robot controllers: bring-up, SYNC, PDOs, heartbeats, odometry.
cleaning_library(motor_master
  SOURCES master_config.cpp odometry.cpp sdo_client.cpp remote_drive.cpp motor_master.cpp
  DEPS canopen Eigen3::Eigen yaml-cpp fmt::fmt)
