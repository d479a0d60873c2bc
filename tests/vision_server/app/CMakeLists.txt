# The vision server's core (unit) and the vision_server process over real LCM (integration).
cleaning_test(vision_server_core_tests
  SOURCES server_core_test.cpp
  DEPS vision_server_core
  LABEL unit)
# Each pytest test in its own network namespace.
foreach(t templates_loaded_by_a_client_are_matched_and_results_published
          bad_requests_are_refused_counted_and_harmless
          free_space_and_litter_messages_come_with_every_frame
          in_lockstep_a_frame_is_processed_before_its_tick_is_acknowledged)
  add_test(NAME vision_server_process.${t}
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/netns-run ${CMAKE_SOURCE_DIR}/.venv/bin/python -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_vision_server_process.py -k ${t}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(vision_server_process.${t} PROPERTIES LABELS integration TIMEOUT 60
    ENVIRONMENT "CLEANING_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()
