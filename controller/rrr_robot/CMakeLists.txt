# rrr_robot: the simulated robot process (controller/hardware/README.md).
add_executable(rrr_robot main.cpp)
target_link_libraries(rrr_robot PRIVATE rrr_lcm_bridge CLI11::CLI11)
target_compile_definitions(rrr_robot PRIVATE RRR_DEFAULT_CONFIG="${RRR_DEFAULT_CONFIG}")
set_target_properties(rrr_robot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
