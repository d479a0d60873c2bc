cmake_minimum_required(VERSION 3.25)
project(robot_cleaning VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(Dependencies)   # every find_package of the project, in one place
include(Conventions)    # cleaning_library(), cleaning_executable(), cleaning_test()

enable_testing()

# Each folder owns one part (DESIGN.md). Folders that a later issue fills in are
# added as soon as they have a CMakeLists.txt.
foreach(dir lcmtypes pal robots vision_server unix_host sim tests)
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
