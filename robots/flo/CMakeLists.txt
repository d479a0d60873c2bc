# Flo's controller: the logic (flo_control: wall filter, PID, its ABBA node types, the
# brain) and the `flo` executable over LCM and its CAN motor bus.
cleaning_library(flo_control
  SOURCES announce.cpp behaviours.cpp brain.cpp config.cpp landmarks.cpp open_side.cpp pid.cpp stuck_monitor.cpp wall_filter.cpp wheel_guard.cpp whisker_monitor.cpp
  DEPS abba abba_io pal_core Eigen3::Eigen)
cleaning_executable(flo SOURCES main.cpp DEPS flo_control abba_lcm pal_unit robot_base robot_radio lcmtypes)
