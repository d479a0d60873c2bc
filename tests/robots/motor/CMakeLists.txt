# Tests of the motor bus: codec, drive logic, master logic (unit); over a real pal_can bus
# and against python-canopen (integration).
cleaning_test(test_motor_canopen SOURCES test_codec.cpp DEPS canopen LABEL unit)
cleaning_test(test_motor_drive_parts SOURCES test_drive_parts.cpp DEPS motor_drive LABEL unit)
cleaning_test(test_motor_drive_node SOURCES test_drive_node.cpp DEPS motor_drive LABEL unit)
cleaning_test(test_motor_master SOURCES test_master.cpp DEPS motor_master motor_drive LABEL unit)
cleaning_test(test_motor_odometry_config SOURCES test_odometry_config.cpp DEPS motor_master LABEL unit)

# Over a real pal_can bus (udpmc in a private network namespace) and against python canopen.
if(TARGET pal_can)
  foreach(tool motor_drive_harness motor_master_harness)
    add_executable(${tool} ${tool}.cpp)
    target_link_libraries(${tool} PRIVATE motor_master motor_drive pal_can CLI11::CLI11 fmt::fmt)
    set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    cleaning_warnings(${tool})
  endforeach()
  cleaning_test(test_motor_udpmc SOURCES test_udpmc.cpp DEPS motor_master motor_drive pal_can
                LABEL integration TIMEOUT 120)
endif()
if(TARGET pal_can AND EXISTS ${CMAKE_SOURCE_DIR}/.venv/bin/python)
  # In a private network namespace: multicast on lo only, so nothing leaves the host.
  add_test(NAME motor_canopen_interop
           COMMAND unshare -n sh -c "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec ${CMAKE_SOURCE_DIR}/.venv/bin/python -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_canopen_interop.py")
  set_tests_properties(motor_canopen_interop PROPERTIES LABELS integration TIMEOUT 120
                       ENVIRONMENT "MOTOR_HARNESS_DIR=${CMAKE_BINARY_DIR}/tests")
endif()
if(TARGET pal_can AND EXISTS ${CMAKE_SOURCE_DIR}/scripts/vcan-run)
  # The same tests on kernel SocketCAN (vcan0), natively or in user-mode Linux.
  add_test(NAME motor_bus_vcan
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/vcan-run --timeout 300 -- $<TARGET_FILE:test_motor_udpmc>)
  set_tests_properties(motor_bus_vcan PROPERTIES LABELS vcan TIMEOUT 400 ENVIRONMENT "MOTOR_BUS_URL=socketcan:vcan0")
endif()
