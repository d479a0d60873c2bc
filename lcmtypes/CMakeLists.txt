# LCM types of package `cleaning`, generated at build time (lcm 1.3.1 has no CMake
# support): C++ headers (target lcmtypes), a Java jar for lcm-spy (lcmtypes_jar) and a
# Python package for tools and tests. Generated code stays in the build tree.
file(GLOB LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
list(SORT LCM_FILES)
set(GEN ${CMAKE_CURRENT_BINARY_DIR})
set(HPP "")
set(JAVA "")
set(PY "")
foreach(f ${LCM_FILES})
  get_filename_component(n ${f} NAME_WE)
  list(APPEND HPP ${GEN}/cpp/cleaning/${n}.hpp)
  list(APPEND JAVA ${GEN}/java/cleaning/${n}.java)
  list(APPEND PY ${GEN}/python/cleaning/${n}.py)
endforeach()

add_custom_command(
  OUTPUT ${HPP} ${JAVA} ${PY}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${GEN}/cpp ${GEN}/java ${GEN}/python
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${GEN}/cpp ${LCM_FILES}
  COMMAND ${LCM_GEN} --java --jpath ${GEN}/java ${LCM_FILES}
  COMMAND ${LCM_GEN} --python --ppath ${GEN}/python ${LCM_FILES}
  DEPENDS ${LCM_FILES}
  COMMENT "lcm-gen: ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm"
  VERBATIM)
add_custom_target(lcmtypes_gen DEPENDS ${HPP} ${PY})

add_library(lcmtypes INTERFACE)
add_dependencies(lcmtypes lcmtypes_gen)
# Generated code is not ours: SYSTEM keeps our warnings-as-errors off it.
target_include_directories(lcmtypes SYSTEM INTERFACE ${GEN}/cpp)
target_link_libraries(lcmtypes INTERFACE PkgConfig::LCM)

# The jar lcm-spy needs to show every type (it finds them by fingerprint).
set(LCM_JAR /usr/share/java/lcm.jar)
set(TYPES_JAR ${CMAKE_BINARY_DIR}/share/cleaning_lcmtypes.jar)
add_custom_command(
  OUTPUT ${TYPES_JAR}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${GEN}/classes
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}/classes ${CMAKE_BINARY_DIR}/share
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp ${LCM_JAR} -d ${GEN}/classes ${JAVA}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${TYPES_JAR} -C ${GEN}/classes .
  DEPENDS ${JAVA}
  COMMENT "javac + jar: cleaning_lcmtypes.jar"
  VERBATIM)
add_custom_target(lcmtypes_jar ALL DEPENDS ${TYPES_JAR})
add_custom_target(lcmtypes_python ALL DEPENDS ${PY})
