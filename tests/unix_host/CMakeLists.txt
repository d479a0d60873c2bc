cleaning_test(unix_host_tests SOURCES link_test.cpp relay_test.cpp DEPS unix_host_radio LABEL unit)
add_test(NAME unix_host_relay_processes
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run ${CMAKE_SOURCE_DIR}/.venv/bin/python -m pytest -q -p no:cacheprovider
          ${CMAKE_CURRENT_SOURCE_DIR}/test_relay_process.py
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(unix_host_relay_processes PROPERTIES LABELS integration TIMEOUT 120
  ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR}")
cleaning_test(unix_host_gui_tests SOURCES gui/view_test.cpp DEPS unix_host_gui LABEL unit)
