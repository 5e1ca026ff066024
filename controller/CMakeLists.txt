# controller: control laws, limits and trajectories. Uses core only.
add_library(rrr_controller STATIC
  src/trajectory.cpp
  src/task_space_goal.cpp
  src/limits.cpp
)
target_include_directories(rrr_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_controller PUBLIC rrr_core)
