# Joh's controller: geometry, pile placement, steering, perception and the network's rules
# against worked numbers and scripted inputs; acknowledge-and-retry for the radio.
cleaning_test(joh_control_tests
  SOURCES test_flo_reckoning.cpp test_joh.cpp test_pile_places.cpp test_radio.cpp
  DEPS joh_control robot_radio pal_core LABEL unit TIMEOUT 60)

# The whole set with Joh in lockstep through the launcher, in a network namespace of its
# own: the lab, a lossy radio, the vision server killed and restarted.
add_test(NAME joh_stack_lockstep
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run ${CMAKE_SOURCE_DIR}/.venv/bin/python -m pytest -q -s
          -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_joh_stack.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(joh_stack_lockstep PROPERTIES LABELS integration TIMEOUT 900
  ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR}")
cleaning_mission_tests(joh_stack_lockstep)

# The whole set (both robots) on vcan through the launcher (a kernel CAN stack: user-mode
# Linux, one CPU, where this kernel has none), against the same run on udpmc, which the test
# makes too in a network namespace of its own: the same world to the bit (state_hash, litter,
# robots.joh), Joh driving and vacuuming over vcan1. Measured on the 2-core machine, otherwise
# idle: on vcan the set makes a sim second in 1.6-1.7 wall s (60 sim s in 95 wall s, 150 in
# 239, 180 in 298), on udpmc in 0.16-0.19 (180 in 29); with user-mode Linux's start and stop
# and the reading of the logs the whole test took 354 s for these 180 sim s (297 s for 150).
add_test(NAME joh_stack.vcan
  COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python -m pytest -q -s -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_joh_vcan.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
# One user-mode Linux at a time (each has one CPU, the machine two, and other tests run
# beside them; under heavy load this run went past 5 wall s per sim s and hit its then 780 s
# subprocess timeout, and on a slow day (2026-12-21: the benchmarks 1.5-2.5x slower) it made
# 2.9 wall s per sim s, 596 s for the whole test; 948 s in a fresh clone's suite on
# 2026-12-22): flo_stack.vcan takes the same lock. 90 sim s since 2026-12-24 (180 before): a CI
# run made 18-20 wall s a sim second from the start (its first 105 sim s in 2000 s) while
# flo_stack.vcan kept its usual pace; at that pace 90 s still ends within the test's 2000 s, and
# the test gives up early (naming the pace) when even that cannot be. Here: 111 s for the test.
set_tests_properties(joh_stack.vcan PROPERTIES LABELS vcan TIMEOUT 2300 RESOURCE_LOCK user_mode_linux
  ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR};JOH_VCAN_DURATION=90;PYTHONDONTWRITEBYTECODE=1")
cleaning_mission_tests(joh_stack.vcan)

# report.json's robots.joh figures (scripts/lib/joh_report.py) on a run.lcmlog written by
# hand, each figure against the number it must be.
add_test(NAME joh_report
  COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_joh_report.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(joh_report PROPERTIES LABELS unit TIMEOUT 60
  ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
