# description: reads an arm (a URDF file, a DH table in JSON, a shipped name)
# into core's RobotDescription. Uses core only (and liburdfdom, nlohmann-json).

# liburdfdom (Debian: liburdfdom-dev) ships a CMake config with imported
# targets urdfdom::urdfdom_model etc. (/usr/lib/<arch>/urdfdom/cmake).
find_package(urdfdom CONFIG)
if(NOT urdfdom_FOUND)
  message(FATAL_ERROR "urdfdom not found (Debian: liburdfdom-dev); ${RRR_INSTALL_HINT}")
endif()

# example-robot-data (the pinned PyPI wheel in .venv) holds the shipped
# UR5 and Panda URDFs. Found at configure time (re-run cmake after
# installing it); -DRRR_EXAMPLE_ROBOT_DATA_DIR=<robots folder> overrides.
if(NOT RRR_EXAMPLE_ROBOT_DATA_DIR)
  file(GLOB RRR_ERD_GLOB
    "${CMAKE_SOURCE_DIR}/.venv/lib/python3*/site-packages/cmeel.prefix/share/example-robot-data/robots")
  set(RRR_ERD_DIR "")
  if(RRR_ERD_GLOB)
    list(GET RRR_ERD_GLOB 0 RRR_ERD_DIR)
  endif()
else()
  set(RRR_ERD_DIR "${RRR_EXAMPLE_ROBOT_DATA_DIR}")
endif()
if(RRR_ERD_DIR)
  message(STATUS "example-robot-data: ${RRR_ERD_DIR}")
else()
  message(WARNING "example-robot-data not found in .venv: the shipped \"ur5\" and \"panda\" will not load; "
                  "${RRR_INSTALL_HINT}, then re-run cmake")
endif()

add_library(rrr_description STATIC
  src/urdf_description.cpp
  src/dh_description_json.cpp
  src/shipped_robots.cpp
)
target_include_directories(rrr_description PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rrr_description PUBLIC rrr_core nlohmann_json::nlohmann_json
                      PRIVATE urdfdom::urdfdom_model)
set_source_files_properties(src/shipped_robots.cpp PROPERTIES COMPILE_DEFINITIONS
  "RRR_EXAMPLE_ROBOT_DATA_DIR=\"${RRR_ERD_DIR}\"")
