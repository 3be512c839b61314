# LCM message types of package mc: C++ headers from lcm-gen, generated checks and test
# helpers (gen_msg_support.py), and a Java jar for lcm-spy. Nothing generated is committed.
file(GLOB MC_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(MC_CHANNELS_YAML ${PROJECT_SOURCE_DIR}/config/channels.yaml)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)

set(lcm_headers)
foreach(lcm_file ${MC_LCM_FILES})
  get_filename_component(type ${lcm_file} NAME_WE)
  list(APPEND lcm_headers ${gen_dir}/mc/${type}.hpp)
endforeach()
set(support_headers ${gen_dir}/mc/msg_check.hpp ${gen_dir}/mc/msg_testing.hpp ${gen_dir}/mc/channels.hpp
  ${gen_dir}/mc/msg_summary.hpp)

add_custom_command(
  OUTPUT ${lcm_headers}
  COMMAND ${LCM_GEN} -x --cpp-std c++11 --cpp-hpath ${gen_dir} ${MC_LCM_FILES}
  DEPENDS ${MC_LCM_FILES}
  COMMENT "lcm-gen: C++ headers for ${CMAKE_CURRENT_SOURCE_DIR}"
  VERBATIM)
add_custom_command(
  OUTPUT ${support_headers}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_msg_support.py ${gen_dir} ${MC_CHANNELS_YAML} ${MC_LCM_FILES}
  DEPENDS ${MC_LCM_FILES} ${MC_CHANNELS_YAML} ${CMAKE_CURRENT_SOURCE_DIR}/gen_msg_support.py
  COMMENT "gen_msg_support.py: message checks, test helpers, summaries and channel names"
  VERBATIM)
add_custom_target(mc_lcmtypes_gen DEPENDS ${lcm_headers} ${support_headers})

# Header-only: the generated types, their checks and the channel names.
add_library(mc_lcmtypes INTERFACE)
add_dependencies(mc_lcmtypes mc_lcmtypes_gen)
target_include_directories(mc_lcmtypes SYSTEM INTERFACE ${gen_dir})
target_include_directories(mc_lcmtypes INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mc_lcmtypes INTERFACE PkgConfig::LCM)

# Java jar of the same types, for lcm-spy (scripts/mc spy).
find_package(Java COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(Java_FOUND AND LCM_JAR)
  set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(MC_TYPES_JAR ${CMAKE_CURRENT_BINARY_DIR}/mc_lcmtypes.jar CACHE INTERNAL "")
  add_custom_command(
    OUTPUT ${MC_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${java_dir}/src ${java_dir}/classes
    COMMAND ${LCM_GEN} -j --jpath ${java_dir}/src ${MC_LCM_FILES}
    COMMAND ${CMAKE_COMMAND} -DSRC=${java_dir}/src -DOUT=${java_dir}/sources.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/list_java.cmake
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -encoding UTF-8 -cp ${LCM_JAR} -d ${java_dir}/classes @${java_dir}/sources.txt
    COMMAND ${Java_JAR_EXECUTABLE} cf ${MC_TYPES_JAR} -C ${java_dir}/classes .
    DEPENDS ${MC_LCM_FILES}
    COMMENT "lcm-gen -j: Java types jar for lcm-spy"
    VERBATIM)
  add_custom_target(mc_lcmtypes_jar ALL DEPENDS ${MC_TYPES_JAR})
else()
  message(STATUS "Java or lcm.jar not found: no types jar for lcm-spy")
endif()

# Python types of the same (lcm-gen -p: pure-Python decoding), for scripts/mc echo.
set(py_dir ${CMAKE_CURRENT_BINARY_DIR}/python)
add_custom_command(
  OUTPUT ${py_dir}/mc/__init__.py
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${py_dir}
  COMMAND ${LCM_GEN} -p --ppath ${py_dir} ${MC_LCM_FILES}
  DEPENDS ${MC_LCM_FILES}
  COMMENT "lcm-gen -p: Python types for scripts/mc echo"
  VERBATIM)
add_custom_target(mc_lcmtypes_python ALL DEPENDS ${py_dir}/mc/__init__.py)
