# Joh's controller: geometry, pile placement, steering, perception and the network's rules
# against worked numbers and scripted inputs; acknowledge-and-retry for the radio.
cleaning_test(joh_control_tests
  SOURCES test_joh.cpp test_radio.cpp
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

# report.json's robots.joh figures (scripts/lib/joh_report.py) on a run.lcmlog written by
# hand, each figure against the number it must be.
add_test(NAME joh_report
  COMMAND ${CMAKE_SOURCE_DIR}/.venv/bin/python -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_joh_report.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(joh_report PROPERTIES LABELS unit TIMEOUT 60
  ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
