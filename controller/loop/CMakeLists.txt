# loop: the configuration (reader, schema, trajectory goals), the fixed-step
# control loop on its real-time thread, and the run summary. No LCM, no threads
# of its own.
add_library(rrr_loop STATIC
  src/parameters_json.cpp
  src/loop_config.cpp
  src/trajectory_config.cpp
  src/task_goal.cpp
  src/control_law.cpp
  src/control_loop.cpp
  src/tick_sample.cpp
  src/summary.cpp
  src/parameter_truth.cpp
  src/realtime_settings.cpp
)
target_include_directories(rrr_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(rrr_loop PUBLIC rrr_planner_settings rrr_hardware rrr_controller rrr_description rrr_core nlohmann_json::nlohmann_json Threads::Threads)
