# description: reads an arm (a URDF file, a DH table in JSON, a shipped name)
# into core's RobotDescription. Uses core only (and liburdfdom, nlohmann-json).
add_library(rrr_description STATIC
  src/load_robot.cpp
)
target_include_directories(rrr_description PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_description PUBLIC rrr_core nlohmann_json::nlohmann_json)
