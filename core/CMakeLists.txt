# core: math, models and plant. Knows nothing of controller, LCM or I/O.
add_library(rrr_core STATIC
  src/puma560.cpp
  src/rrr_parameters.cpp
  src/rrr_dynamics.cpp
  src/rrr_regressor.cpp
  src/rrr_dh_chain.cpp
  src/robot_description.cpp
  src/parameter_projection.cpp
  src/plant.cpp
  src/cvode_plant.cpp
  src/plant_dynamics.cpp
  src/joint_friction.cpp
  src/joint_sensors.cpp
)
target_include_directories(rrr_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_core PUBLIC Eigen3::Eigen
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense
          SUNDIALS::sunnonlinsolfixedpoint)
