# rrr_control: the real-time executable. config/ holds the shipped configurations.
set(RRR_DEFAULT_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/config/default.json CACHE INTERNAL "")
set(RRR_PUMA_CONFIG ${CMAKE_CURRENT_SOURCE_DIR}/config/puma560.json CACHE INTERNAL "")
set(RRR_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/config CACHE INTERNAL "")
add_executable(rrr_control main.cpp)
target_link_libraries(rrr_control PRIVATE rrr_lcm_bridge CLI11::CLI11)
target_compile_definitions(rrr_control PRIVATE RRR_DEFAULT_CONFIG="${RRR_DEFAULT_CONFIG}")
