# Flo's controller: filter, PID, whisker monitor and landmark detectors against worked
# numbers and scripted runs, the announcements, and the brain in the world in-process.
cleaning_test(flo_control_tests
  SOURCES test_wall_filter.cpp test_pid.cpp test_announce.cpp test_whisker_monitor.cpp test_landmarks.cpp test_wheel_guard.cpp test_stuck_monitor.cpp test_open_side.cpp
  DEPS flo_control LABEL unit TIMEOUT 60)
cleaning_test(flo_closed_loop_tests
  SOURCES test_closed_loop.cpp
  DEPS flo_control sim_world LABEL unit TIMEOUT 300)

# The whole Flo stack through the launcher (sim, drive_flo, unix_host, flo): on udpmc in a
# network namespace of its own (10 simulated minutes in lockstep, about a minute), and on
# vcan (scripts/launch runs it on a kernel CAN stack, user-mode Linux where this kernel has
# none: the same 10 minutes, about 6 minutes of wall time, 14-19 on a slow day, and the same
# figures to the bit).
# And Flo's faults.
set(flo_py ${CMAKE_SOURCE_DIR}/.venv/bin/python -m pytest -q -s -p no:cacheprovider)
add_test(NAME flo_stack.udpmc
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run ${flo_py} ${CMAKE_CURRENT_SOURCE_DIR}/test_flo_stack.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(flo_stack.udpmc PROPERTIES LABELS integration TIMEOUT 400
  ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR};FLO_CAN=udpmc;FLO_DURATION=600;PYTHONDONTWRITEBYTECODE=1")
add_test(NAME flo_stack.vcan
  COMMAND ${flo_py} ${CMAKE_CURRENT_SOURCE_DIR}/test_flo_stack.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(flo_stack.vcan PROPERTIES LABELS vcan TIMEOUT 2700 RESOURCE_LOCK user_mode_linux
  ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR};FLO_CAN=vcan;FLO_DURATION=600;PYTHONDONTWRITEBYTECODE=1")
# One of Flo's fault tests: a test function of test_flo_faults.py, in a network namespace of
# its own; further arguments are more test properties.
function(flo_fault_test name fn)
  add_test(NAME flo_faults.${name}
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run ${flo_py} ${CMAKE_CURRENT_SOURCE_DIR}/test_flo_faults.py::${fn}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(flo_faults.${name} PROPERTIES LABELS integration TIMEOUT 300 ${ARGN}
    ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endfunction()
flo_fault_test(stuck_whisker test_stuck_whisker_is_noticed_and_flo_stops)
# Real time: wants the machine to itself.
flo_fault_test(drive_node_killed test_drive_node_killed_flo_stops_and_carries_on RUN_SERIAL TRUE)
flo_fault_test(master_stalled test_master_stalled_in_lockstep_the_drives_wait_and_the_run_goes_on)
cleaning_mission_tests(flo_stack.udpmc flo_stack.vcan)

# Not a test: a survey of Flo's collisions from twenty start poses (collision_survey.cpp),
# for judging a rule over many trajectories rather than one.
cleaning_executable(flo_collision_survey SOURCES collision_survey.cpp DEPS flo_control sim_world CLI11::CLI11)
target_compile_definitions(flo_collision_survey PRIVATE CLEANING_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
