# controller: the control side, one layer per sub-folder, each using only
# the ones listed before it:
#   description/   an arm from a URDF, a DH table or a shipped name      (core)
#   (this folder)  control laws, limits, trajectories, task-space goals  (core)
#   planner/       nonlinear MPC around obstacles (CasADi)               (+ core)
#                  (rrr_planner_settings: the plan and its messages, no CasADi)
#   hardware/      the robot's side of the wire: validation, watchdog,
#                  braking (RobotServo)                                  (+ controller)
#   loop/          configuration, the fixed-step loop, summary           (+ hardware, rrr_planner_settings)
#   lcm_bridge/    telemetry publisher, command server, trace, planner
#                  thread, app                                           (+ loop, planner, LCM)
#   rrr_control/   the executable and its shipped configurations         (+ lcm_bridge)
#   rrr_robot/     the simulated robot process (RobotNode)               (+ lcm_bridge)
add_library(rrr_controller STATIC
  src/trajectory.cpp
  src/task_space_goal.cpp
  src/limits.cpp
  src/puma560_ik.cpp
  src/dls_ik.cpp
)
target_include_directories(rrr_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_controller PUBLIC rrr_core)

add_subdirectory(description)
add_subdirectory(planner)
add_subdirectory(hardware)
add_subdirectory(loop)
add_subdirectory(lcm_bridge)
add_subdirectory(rrr_control)
add_subdirectory(rrr_robot)
