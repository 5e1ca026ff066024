cmake_minimum_required(VERSION 3.25)
project(rrr_control VERSION 0.1.0 LANGUAGES C CXX)

# Layers, dependencies pointing one way:
#   core/        math, models, plant           (Eigen, SUNDIALS)
#   controller/  control laws, trajectories    (core)
#   lcm_types/   message definitions           (lcm-gen at build time)
#     loop/        the fixed-step loop, configuration, summary   (core, controller)
#     lcm_bridge/  telemetry and command threads                 (loop, LCM)
#     rrr_control/ the real-time executable                      (lcm_bridge)
#   tools/       rrr_model CLI, benchmarks, log/plot tools (C++ tools use the
#                layers above; the Python tools read messages only)
#   tests/       Catch2 suite through CTest

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(RRR_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(RRR_FUZZ "Build the libFuzzer targets only (clang)" OFF)
option(RRR_NESTED "A sanitizer build run from the main suite: no nested sanitizer, fuzz or netns entries" OFF)
set(RRR_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined or thread")
option(RRR_CCACHE "Compile through ccache when it is installed (tools/install_deps.sh installs it)" ON)
# The suite builds the project four times with four sets of flags (main,
# AddressSanitizer, ThreadSanitizer, fuzzing); with ccache, the next build of
# the same sources (the next CI run's fresh clone) reuses each unchanged
# compile from ~/.cache/ccache. A C++ launcher given on the
# command line wins; -DRRR_CCACHE=OFF turns it off for the main build (the
# suite's nested builds use ccache whenever it is installed).
if(RRR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(RRR_CCACHE_PROGRAM ccache)
  if(RRR_CCACHE_PROGRAM)
    # A clone at another path hits the same entries: base_dir makes the
    # paths inside the source tree relative to the compile's directory, and
    # nohashdir leaves that directory out of the hash of a compile with debug
    # info (the sanitizer and fuzzing trees; their line tables then name the
    # first clone's directory). ccache's manual warns that relative paths in
    # dependency files can confuse Make; with CMake 3.25's Makefiles and
    # ccache 4.7 (Debian 12) a second build does nothing and a changed header
    # rebuilds its users, in the top folder and in sub-folders (tried).
    set(RRR_CCACHE_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
                            ${RRR_CCACHE_PROGRAM})
    set(CMAKE_C_COMPILER_LAUNCHER ${RRR_CCACHE_LAUNCHER})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${RRR_CCACHE_LAUNCHER})
    message(STATUS "Compiling through ${RRR_CCACHE_PROGRAM} (base_dir ${PROJECT_SOURCE_DIR})")
  endif()
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(RRR_WERROR)
  add_compile_options(-Werror)
endif()
if(RRR_FUZZ)
  # Coverage instrumentation for the libraries under test, not only the targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RRR_SANITIZE)
  add_compile_options(-fsanitize=${RRR_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${RRR_SANITIZE})
endif()

set(RRR_INSTALL_HINT "run ./tools/install_deps.sh (Debian 12, as root)")

# --- Dependencies ----------------------------------------------------------
find_package(Eigen3 3.4 CONFIG)
if(NOT Eigen3_FOUND)
  message(FATAL_ERROR "Eigen3 >= 3.4 not found (Debian: libeigen3-dev); ${RRR_INSTALL_HINT}")
endif()

find_package(SUNDIALS CONFIG COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense sunnonlinsolfixedpoint)
if(NOT SUNDIALS_FOUND)
  message(FATAL_ERROR "SUNDIALS (CVODE, serial N_Vector, dense linear solver) not found "
                      "(Debian: libsundials-dev); ${RRR_INSTALL_HINT}")
endif()

find_package(nlohmann_json 3.10 CONFIG)
if(NOT nlohmann_json_FOUND)
  message(FATAL_ERROR "nlohmann_json not found (Debian: nlohmann-json3-dev); ${RRR_INSTALL_HINT}")
endif()

# LCM: prefer the pinned PyPI wheel in the project virtualenv (.venv), which
# ships lcmConfig.cmake; a system-wide LCM (CMAKE_PREFIX_PATH or lcm_DIR) works too.
file(GLOB RRR_VENV_LCM_DIRS "${CMAKE_SOURCE_DIR}/.venv/lib/python3*/site-packages/lib/lcm/cmake")
find_package(lcm CONFIG HINTS ${RRR_VENV_LCM_DIRS})
if(NOT lcm_FOUND)
  message(FATAL_ERROR "LCM not found: install the pinned lcm wheel into .venv or set lcm_DIR; ${RRR_INSTALL_HINT}")
endif()
message(STATUS "LCM ${LCM_VERSION} from ${lcm_DIR}")

# CasADi (the planner's solvers): the pinned PyPI wheel in .venv ships the C++
# headers, libcasadi, its plugins (sqpmethod, qrqp, osqp, ...) and
# casadi-config.cmake; a system-wide CasADi (casadi_DIR) works too.
file(GLOB RRR_VENV_CASADI_DIRS "${CMAKE_SOURCE_DIR}/.venv/lib/python3*/site-packages/casadi/cmake")
find_package(casadi CONFIG HINTS ${RRR_VENV_CASADI_DIRS})
if(NOT casadi_FOUND)
  message(FATAL_ERROR "CasADi not found: install the pinned casadi wheel into .venv or set casadi_DIR; ${RRR_INSTALL_HINT}")
endif()
message(STATUS "CasADi from ${casadi_DIR}")

find_package(CLI11 2.1 CONFIG)
if(NOT CLI11_FOUND)
  message(FATAL_ERROR "CLI11 not found (Debian: libcli11-dev); ${RRR_INSTALL_HINT}")
endif()

find_package(Catch2 2.13)
if(NOT Catch2_FOUND)
  message(FATAL_ERROR "Catch2 2.13 not found (Debian: catch2); ${RRR_INSTALL_HINT}")
endif()

# Python for the tools: the project virtualenv if present.
if(EXISTS "${CMAKE_SOURCE_DIR}/.venv/bin/python")
  set(RRR_PYTHON "${CMAKE_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH "Python with lcm, numpy, matplotlib")
else()
  find_program(RRR_PYTHON NAMES python3 REQUIRED)
endif()

# --- Layers ----------------------------------------------------------------
add_subdirectory(core)
add_subdirectory(lcm_types)
add_subdirectory(controller)
add_subdirectory(tools)

enable_testing()
if(RRR_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(tests)
endif()
