# tools: the rrr_model inspection CLI, the benchmarks, and (Python) log and
# plot tools. They use core, controller and the loop; nothing below includes them.
add_library(rrr_tools_common INTERFACE)
target_include_directories(rrr_tools_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(rrr_tools_common INTERFACE CLI11::CLI11)

# The planner in closed loop with the plant (rrr_model plan, bench_planner_scenarios).
add_library(rrr_planned_move STATIC rrr_model/planned_move.cpp)
target_include_directories(rrr_planned_move PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/rrr_model)
target_link_libraries(rrr_planned_move PUBLIC rrr_loop rrr_planner rrr_core nlohmann_json::nlohmann_json)

add_executable(rrr_model rrr_model/main.cpp)
target_link_libraries(rrr_model PRIVATE rrr_tools_common rrr_planned_move rrr_loop rrr_planner rrr_core)

# The sanitizer builds (RRR_NESTED) run the tests only: no benchmarks, which
# took about a third of their compile time.
if(RRR_NESTED)
  return()
endif()

# Benchmarks (not part of the test suite; tools/bench/run_benchmarks.sh runs them all).
foreach(b bench_plant bench_dynamics bench_loop bench_rt bench_integrators)
  add_executable(${b} bench/${b}.cpp)
  target_link_libraries(${b} PRIVATE rrr_loop rrr_tools_common)
  target_compile_definitions(${b} PRIVATE RRR_DEFAULT_CONFIG="${RRR_DEFAULT_CONFIG}")
endforeach()
add_executable(bench_subscriber bench/bench_subscriber.cpp)
target_link_libraries(bench_subscriber PRIVATE rrr_lcm_types rrr_tools_common)
add_executable(bench_robot_echo bench/bench_robot_echo.cpp)
target_link_libraries(bench_robot_echo PRIVATE rrr_lcm_types CLI11::CLI11)

# Pinocchio as a baseline and a check of our dynamics (the PyPI wheel
# pin==4.1.0 in .venv, from `tools/install_deps.sh --with-pinocchio`):
# bench_pinocchio, and the CTest test_pinocchio_urdf (tests/CMakeLists.txt).
# Built when the wheel is found, unless -DRRR_PINOCCHIO_BENCH=OFF;
# -DRRR_PINOCCHIO_BENCH=ON without it is an error. Its algorithm templates are
# instantiated in bench_pinocchio.cpp with our own flags: the wheel's
# precompiled instantiations (libpinocchio_default) are not linked; its URDF
# parser (libpinocchio_parsers) is.
file(GLOB RRR_CMEEL_PREFIX "${PROJECT_SOURCE_DIR}/.venv/lib/python3*/site-packages/cmeel.prefix")
set(RRR_PIN_FOUND OFF)
if(RRR_CMEEL_PREFIX)
  list(GET RRR_CMEEL_PREFIX 0 RRR_CMEEL_PREFIX)
  if(EXISTS "${RRR_CMEEL_PREFIX}/include/pinocchio/multibody.hpp" AND EXISTS "${RRR_CMEEL_PREFIX}/lib/libpinocchio_parsers.so")
    set(RRR_PIN_FOUND ON)
  endif()
endif()
option(RRR_PINOCCHIO_BENCH "Build bench_pinocchio and test_pinocchio_urdf against the pin wheel in .venv" ${RRR_PIN_FOUND})
if(RRR_PINOCCHIO_BENCH AND NOT RRR_PIN_FOUND)
  message(FATAL_ERROR "Pinocchio (pin wheel) not found in .venv: run ./tools/install_deps.sh --with-pinocchio")
endif()
if(RRR_PINOCCHIO_BENCH)
  message(STATUS "Pinocchio: ${RRR_CMEEL_PREFIX} (bench_pinocchio, test_pinocchio_urdf)")
  add_executable(bench_pinocchio bench/bench_pinocchio.cpp)
  target_include_directories(bench_pinocchio SYSTEM PRIVATE ${RRR_CMEEL_PREFIX}/include)
  target_compile_definitions(bench_pinocchio PRIVATE BOOST_MPL_LIMIT_LIST_SIZE=30 BOOST_MPL_LIMIT_VECTOR_SIZE=30
                             BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS BOOST_FUSION_INVOKE_MAX_ARITY=12
                             RRR_URDF_FIXTURES="${PROJECT_SOURCE_DIR}/tests/urdf")
  target_compile_options(bench_pinocchio PRIVATE -include functional -Wno-deprecated-declarations)
  target_link_libraries(bench_pinocchio PRIVATE rrr_core rrr_description rrr_tools_common nlohmann_json::nlohmann_json
                        ${RRR_CMEEL_PREFIX}/lib/libpinocchio_parsers.so)
  set_target_properties(bench_pinocchio PROPERTIES BUILD_RPATH "${RRR_CMEEL_PREFIX}/lib")
endif()

# The planner's time per solve (controller/planner): RTI and full convergence.
add_executable(bench_planner bench/bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE rrr_planner rrr_tools_common nlohmann_json::nlohmann_json)
# The planner thread's cost to the loop, the same motion with it and with its answers replayed.
add_executable(bench_planner_replay bench/bench_planner_replay.cpp)
target_link_libraries(bench_planner_replay PRIVATE rrr_lcm_bridge rrr_tools_common nlohmann_json::nlohmann_json)
target_compile_definitions(bench_planner_replay PRIVATE RRR_CONFIG_DIR="${RRR_CONFIG_DIR}")
# The planner in closed loop on random obstacle scenarios, constraint against penalty.
add_executable(bench_planner_scenarios bench/bench_planner_scenarios.cpp)
target_link_libraries(bench_planner_scenarios PRIVATE rrr_planned_move rrr_tools_common)
