# hardware: the boundary between the loop and an arm. The robot's side of the
# contract (RobotServo: command validation, zero-order hold, watchdog,
# braking), which rrr_robot runs and a driver for a real arm implements.
# No LCM, no threads.
add_library(rrr_hardware STATIC
  src/robot_servo.cpp
  src/simulated_arm.cpp
)
target_include_directories(rrr_hardware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_hardware PUBLIC rrr_controller rrr_core)
