# lcm_types: message definitions; lcm-gen runs at build time (C++, Python and,
# where a JDK is present, Java for lcm-spy). Generated code lives in the build
# tree only.
include(${LCM_USE_FILE})
set(RRR_LCM_TYPES
  ${CMAKE_CURRENT_SOURCE_DIR}/arm_state_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/arm_state_batch_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/loop_timing_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/command_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/status_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/parameter_estimate_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/planner_goal_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/obstacles_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/plan_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/robot_state_t.lcm
  ${CMAKE_CURRENT_SOURCE_DIR}/robot_command_t.lcm)

lcm_wrap_types(
  CPP_HEADERS RRR_LCM_CPP_HEADERS
  PYTHON_SOURCES RRR_LCM_PY_SOURCES
  DESTINATION ${CMAKE_BINARY_DIR}/lcm_gen
  ${RRR_LCM_TYPES})

add_library(rrr_lcm_types INTERFACE)
add_custom_target(rrr_lcm_gen ALL DEPENDS ${RRR_LCM_CPP_HEADERS} ${RRR_LCM_PY_SOURCES})
add_dependencies(rrr_lcm_types rrr_lcm_gen)
# SYSTEM: lcm-gen output is not ours to warn about.
target_include_directories(rrr_lcm_types SYSTEM INTERFACE ${CMAKE_BINARY_DIR}/lcm_gen)
target_link_libraries(rrr_lcm_types INTERFACE lcm)
# g++ 12 reports -Wmaybe-uninitialized inside lcm-gen's decode() once it is
# inlined, even from a system include (a false positive: the value is written
# by __int64_t_decode_array before use). Silence that one warning for code
# that uses the generated types.
target_compile_options(rrr_lcm_types INTERFACE -Wno-maybe-uninitialized)
set(RRR_LCM_PYTHONPATH ${CMAKE_BINARY_DIR}/lcm_gen CACHE INTERNAL "")

# Java classes and a jar for lcm-spy (which decodes only types it finds as
# Java classes on its CLASSPATH): built by default; tools/lcm_spy.sh uses it.
option(RRR_LCM_JAVA "Build the lcm-spy jar of our message types (needs a JDK)" ON)
if(RRR_LCM_JAVA)
  find_package(Java 11 COMPONENTS Development)
  if(NOT Java_FOUND)
    message(FATAL_ERROR "No JDK for the lcm-spy jar (Debian: default-jdk-headless); ${RRR_INSTALL_HINT}, "
                        "or configure with -DRRR_LCM_JAVA=OFF")
  endif()
  if(NOT TARGET lcm-java)
    message(FATAL_ERROR "This LCM has no Java support (lcm-java target missing); configure with -DRRR_LCM_JAVA=OFF")
  endif()
  include(UseJava)
  lcm_wrap_types(JAVA_SOURCES RRR_LCM_JAVA_SOURCES DESTINATION ${CMAKE_BINARY_DIR}/lcm_java ${RRR_LCM_TYPES})
  get_target_property(RRR_LCM_JAR lcm-java JAR_FILE)
  add_jar(rrr_lcm_jar SOURCES ${RRR_LCM_JAVA_SOURCES} INCLUDE_JARS ${RRR_LCM_JAR}
          OUTPUT_NAME rrr_msgs OUTPUT_DIR ${CMAKE_BINARY_DIR}/lcm_java)
  set(RRR_LCM_JAVA_JAR ${RRR_LCM_JAR} CACHE INTERNAL "")
  message(STATUS "lcm-spy support: build/lcm_java/rrr_msgs.jar")
endif()
