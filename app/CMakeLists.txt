# app: the control loop and the rrr_control executable that wires core and
# controller to the outside (configuration, signals, telemetry).
add_library(rrr_loop STATIC
  src/loop_config.cpp
  src/control_loop.cpp
  src/summary.cpp
)
target_include_directories(rrr_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(rrr_loop PUBLIC rrr_controller rrr_core rrr_cli nlohmann_json::nlohmann_json Threads::Threads)

# The LCM side: publisher and command server threads (never the RT thread).
add_library(rrr_lcm_bridge STATIC src/lcm_bridge.cpp src/control_app.cpp)
target_link_libraries(rrr_lcm_bridge PUBLIC rrr_loop rrr_lcm_types)

add_executable(rrr_control main.cpp)
target_link_libraries(rrr_control PRIVATE rrr_lcm_bridge)
target_compile_definitions(rrr_control PRIVATE RRR_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/default.json")

# Benchmarks (not part of the test suite; tools/bench/run_benchmarks.sh runs them all).
foreach(b bench_plant bench_dynamics bench_loop bench_rt)
  add_executable(${b} ${PROJECT_SOURCE_DIR}/tools/bench/${b}.cpp)
  target_link_libraries(${b} PRIVATE rrr_loop)
  target_compile_definitions(${b} PRIVATE RRR_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/default.json")
endforeach()
target_include_directories(bench_loop PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # alloc_counter.hpp
add_executable(bench_subscriber ${PROJECT_SOURCE_DIR}/tools/bench/bench_subscriber.cpp)
target_link_libraries(bench_subscriber PRIVATE rrr_lcm_types)
