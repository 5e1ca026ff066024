# lcm_bridge: the loop's outside world, never on the real-time thread. One
# concept a file: message mapping, command decoding, the trace file, the
# telemetry publisher and command server threads, and ControlApp, which wires
# them to the loop.
add_library(rrr_lcm_bridge STATIC
  src/message_mapping.cpp
  src/command_decoder.cpp
  src/planner_input_decoder.cpp
  src/trace_writer.cpp
  src/telemetry_publisher.cpp
  src/command_server.cpp
  src/planner_worker.cpp
  src/control_app.cpp
  src/robot_node.cpp
  src/lcm_arm.cpp
)
target_include_directories(rrr_lcm_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_lcm_bridge PUBLIC rrr_loop rrr_planner rrr_lcm_types)
