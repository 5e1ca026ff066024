# tools: the rrr_model inspection CLI, and (Python) log and plot tools.
add_library(rrr_cli STATIC common/cli_args.cpp common/parameters_json.cpp)
target_include_directories(rrr_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(rrr_cli PUBLIC rrr_core nlohmann_json::nlohmann_json)

add_executable(rrr_model rrr_model/main.cpp)
target_link_libraries(rrr_model PRIVATE rrr_cli rrr_core)
