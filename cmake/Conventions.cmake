# Project conventions in one place: warnings as errors for our code, one library per
# folder, tests registered with CTest labels (unit, integration, vcan).

function(cleaning_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()

# cleaning_library(NAME SOURCES... [DEPS targets...]): the folder's library target.
function(cleaning_library name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS;PUBLIC_INCLUDE" ${ARGN})
  add_library(${name} STATIC ${A_SOURCES})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR} ${A_PUBLIC_INCLUDE})
  target_link_libraries(${name} PUBLIC ${A_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  cleaning_warnings(${name})
endfunction()

# cleaning_executable(NAME SOURCES... [DEPS ...]): installed into build/bin.
function(cleaning_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  cleaning_warnings(${name})
endfunction()

# cleaning_test(NAME SOURCES... DEPS ... [LABEL unit|integration|vcan] [TIMEOUT s] [NETNS]
#               [WRAPPER cmd]):
# a GoogleTest binary; each TEST becomes its own CTest test with the label. NETNS runs
# each test in a network namespace of its own (scripts/netns-run), for tests that use
# LCM or udpmc; WRAPPER runs it through another command (scripts/vcan-run).
function(cleaning_test name)
  cmake_parse_arguments(A "NETNS" "LABEL;TIMEOUT;WRAPPER" "SOURCES;DEPS" ${ARGN})
  if(NOT A_LABEL)
    set(A_LABEL unit)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 120)
  endif()
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CLEANING_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CLEANING_BINARY_DIR="${CMAKE_BINARY_DIR}")
  cleaning_warnings(${name})
  if(A_NETNS)
    set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR ${CMAKE_SOURCE_DIR}/scripts/netns-run)
  elseif(A_WRAPPER)
    set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR "${A_WRAPPER}")
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${A_LABEL} TIMEOUT ${A_TIMEOUT}
                       DISCOVERY_TIMEOUT 30)
endfunction()

# cleaning_benchmark(NAME SOURCES... DEPS ...): Google Benchmark binary in build/bench.
function(cleaning_benchmark name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_DEPS} benchmark::benchmark)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  cleaning_warnings(${name})
endfunction()

include(GoogleTest)

# Adds every subfolder of the current folder that has a CMakeLists.txt, except those
# named (relative to the source root) in CLEANING_SKIP, for building around work in progress.
set(CLEANING_SKIP "" CACHE STRING "folders (relative to the source root) not to add")
macro(cleaning_add_subdirectories)
  file(GLOB _children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
  list(SORT _children)
  foreach(_c ${_children})
    file(RELATIVE_PATH _rel ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${_c})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_c} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_c}/CMakeLists.txt
       AND NOT _rel IN_LIST CLEANING_SKIP)
      add_subdirectory(${_c})
    endif()
  endforeach()
endmacro()

# The whole-mission tests (a robot's or the team's stack for simulated minutes, asserting the
# mission figures) run in lockstep with a fixed seed and repeat to the bit. They are the
# longest tests (a few minutes each): -DCLEANING_MISSION_TESTS=OFF registers them disabled,
# for a quicker round while working on something else (ctest shows "Not Run (Disabled)").
option(CLEANING_MISSION_TESTS "run the whole-mission tests (minutes each)" ON)
function(cleaning_mission_tests)
  if(NOT CLEANING_MISSION_TESTS)
    set_tests_properties(${ARGN} PROPERTIES DISABLED TRUE)
  endif()
endfunction()
