# planner: nonlinear model-predictive planning around obstacles, by CasADi
# (multiple shooting, sqpmethod with a Gauss-Newton Hessian). Uses core only;
# not real-time (it allocates): a planner thread, or synchronous offline runs.
#
# rrr_planner_settings: what the loop needs of the planner without CasADi:
# the settings, the Plan it follows (plan.hpp, plan_follower.hpp) and the
# messages to and from the planner thread (plan_exchange.hpp).
add_library(rrr_planner_settings STATIC
  src/planner_settings.cpp
)
target_include_directories(rrr_planner_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_planner_settings PUBLIC rrr_core)

add_library(rrr_planner STATIC
  src/symbolic_arm.cpp
  src/nmpc_planner.cpp
  src/guide_path.cpp
  src/guided_planner.cpp
)
target_include_directories(rrr_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_planner PUBLIC rrr_planner_settings rrr_core casadi::casadi)
# libcasadi loads its solver plugins (libcasadi_nlpsol_sqpmethod.so, ...) from
# its own folder; the executables find libcasadi itself through their rpath.
get_target_property(RRR_CASADI_LIB casadi::casadi IMPORTED_LOCATION_RELEASE)
get_filename_component(RRR_CASADI_LIBDIR "${RRR_CASADI_LIB}" DIRECTORY)
set(RRR_CASADI_LIBDIR "${RRR_CASADI_LIBDIR}" CACHE INTERNAL "libcasadi's folder")
