# Tests of pal_can and the canbus tool.
#   unit:        codec vs python-can's bytes, URL/filter/frame syntax, udpmc over lo, no-CAN errors
#   integration: python-can peers and throughput on udpmc, each in its own network namespace
#   vcan:        a real kernel CAN stack (vcan0/vcan1) through scripts/vcan-run
cleaning_test(pal_can_test
  SOURCES url_test.cpp codec_test.cpp filter_test.cpp text_test.cpp bits_test.cpp
          udpmc_bus_test.cpp socketcan_test.cpp
  DEPS pal_can LABEL unit TIMEOUT 60)

set(vcan_run ${CMAKE_SOURCE_DIR}/scripts/vcan-run)
set(can_python ${CMAKE_SOURCE_DIR}/.venv/bin/python)
set(can_tests ${CMAKE_CURRENT_SOURCE_DIR})

# SocketCAN backend tests on vcan, all in one guest boot.
add_executable(pal_can_vcan_test socketcan_vcan_test.cpp)
target_link_libraries(pal_can_vcan_test PRIVATE pal_can GTest::gtest GTest::gmock GTest::gtest_main)
set_target_properties(pal_can_vcan_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
cleaning_warnings(pal_can_vcan_test)
add_test(NAME pal_can.vcan.socketcan_backend
         COMMAND ${vcan_run} --timeout 120 -- $<TARGET_FILE:pal_can_vcan_test>)
set_tests_properties(pal_can.vcan.socketcan_backend PROPERTIES LABELS vcan TIMEOUT 200)

# pytest files: one CTest test per test function, each in its own namespace or guest.
function(can_pytest file label runner_args)
  # A test function added to the file is a new CTest test: configure again when it changes.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${can_tests}/${file})
  file(STRINGS ${can_tests}/${file} defs REGEX "^def test_")
  foreach(def ${defs})
    string(REGEX REPLACE "^def (test_[a-zA-Z0-9_]+).*" "\\1" fn "${def}")
    get_filename_component(stem ${file} NAME_WE)
    set(name pal_can.${label}.${stem}.${fn})
    separate_arguments(args UNIX_COMMAND "${runner_args}")
    add_test(NAME ${name}
             COMMAND ${vcan_run} ${args} -- ${can_python} -m pytest -q -p no:cacheprovider
                     ${can_tests}/${file}::${fn})
    set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT 200
      ENVIRONMENT "CANBUS=$<TARGET_FILE:canbus>;PYTHONDONTWRITEBYTECODE=1")
    # Rate tests measure the machine as well as the code: run them alone.
    if(fn MATCHES "per_second")
      set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
    endif()
  endforeach()
endfunction()

if(EXISTS ${can_python})
  can_pytest(test_udpmc_peer.py integration "--net-only --timeout 120")
  can_pytest(test_vcan.py vcan "--timeout 150")
else()
  message(WARNING "tests/pal/can: ${can_python} missing (run scripts/setup); python peer and vcan tests not registered")
endif()
