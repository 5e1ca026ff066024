# Catch2 suite through CTest. One test binary per unit under test; every
# test case becomes a CTest entry labelled with its group, so a group runs
# alone with `ctest -L <label>`.
include(Catch)

# Every test case runs in a fresh folder of its own under the build tree
# (test_tmpdir.cpp), so relative paths never land in the source tree.
set(RRR_TEST_TMP_ROOT ${CMAKE_BINARY_DIR}/test_tmp)
file(MAKE_DIRECTORY ${RRR_TEST_TMP_ROOT})

function(rrr_add_test name label)
  add_executable(${name} ${name}.cpp test_tmpdir.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain rrr_controller rrr_core)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools/common)
  target_compile_definitions(${name} PRIVATE RRR_TEST_TMP_ROOT="${RRR_TEST_TMP_ROOT}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  # One label per binary: Catch2 2.13's discovery cannot pass a list of labels.
  # A test name with a ";" is split by CMake into two names that match no
  # test: "-w NoTests" makes such an entry fail instead of passing empty.
  catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests PROPERTIES LABELS "${label}")
  # Per group, for tsan_tests below, which reads the lists once: a test added
  # after that would be left out of the ThreadSanitizer build unnoticed.
  get_property(tsan_listed GLOBAL PROPERTY RRR_TSAN_TESTS_LISTED)
  if(tsan_listed)
    message(FATAL_ERROR "rrr_add_test(${name}): after tsan_tests read the groups; add it above that block")
  endif()
  set_property(GLOBAL APPEND PROPERTY RRR_TEST_BINARIES_${label} ${name})
endfunction()

rrr_add_test(test_rotation kinematics)
rrr_add_test(test_transform kinematics)
rrr_add_test(test_dh_chain kinematics)
rrr_add_test(test_puma560 kinematics)
rrr_add_test(test_rrr_parameters dynamics)
rrr_add_test(test_rrr_dynamics dynamics)
rrr_add_test(test_rrr_regressor dynamics)
if(NOT RRR_SANITIZE)  # the malloc-counting case: the sanitizers bring their own allocator
  target_compile_definitions(test_rrr_regressor PRIVATE RRR_COUNT_ALLOCATIONS=1)
endif()
rrr_add_test(test_rigid_body_dynamics dynamics)
rrr_add_test(test_arm_model dynamics)
rrr_add_test(test_robot_description dynamics)
rrr_add_test(test_chain_regressor dynamics)
rrr_add_test(test_parameter_projection dynamics)
rrr_add_test(test_chain_regressor_alloc alloc)  # replaces malloc: not under the sanitizers
# The arm readers (URDF, DH JSON, shipped names); the UR5 and Panda need
# example-robot-data (tools/install_deps.sh): without it these tests fail.
find_package(urdfdom CONFIG REQUIRED)  # imported targets are per folder; controller/description found it first
rrr_add_test(test_urdf_description description)
target_link_libraries(test_urdf_description PRIVATE rrr_description urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
target_compile_definitions(test_urdf_description PRIVATE RRR_URDF_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/urdf")
# Against Pinocchio on the same URDFs (tools/bench/bench_pinocchio.cpp --check):
# only where the pin wheel is in .venv (tools/CMakeLists.txt, RRR_PINOCCHIO_BENCH).
# 1000 states take 0.05 s.
if(TARGET bench_pinocchio)
  add_test(NAME test_pinocchio_urdf COMMAND bench_pinocchio --check --states 1000)
  set_tests_properties(test_pinocchio_urdf PROPERTIES LABELS "pinocchio" TIMEOUT 60)
endif()

# The robot's side of the wire (controller/hardware): validation, watchdog, braking.
rrr_add_test(test_robot_servo hardware)
target_link_libraries(test_robot_servo PRIVATE rrr_hardware)
if(NOT RRR_SANITIZE)  # the malloc-counting case
  target_compile_definitions(test_robot_servo PRIVATE RRR_COUNT_ALLOCATIONS=1)
endif()
rrr_add_test(test_lcm_arm memq)  # rrr_control's arm over LCM, the test playing the robot on memq://
target_link_libraries(test_lcm_arm PRIVATE rrr_lcm_bridge)
target_compile_definitions(test_lcm_arm PRIVATE RRR_DEFAULT_CONFIG="${RRR_DEFAULT_CONFIG}")
if(NOT RRR_SANITIZE)  # the malloc-counting case
  target_compile_definitions(test_lcm_arm PRIVATE RRR_COUNT_ALLOCATIONS=1)
endif()
rrr_add_test(test_robot_node memq)  # rrr_robot's node over memq:// in real time
target_link_libraries(test_robot_node PRIVATE rrr_lcm_bridge)
target_compile_definitions(test_robot_node PRIVATE RRR_DEFAULT_CONFIG="${RRR_DEFAULT_CONFIG}")
rrr_add_test(test_rrr_model_cli cli)
rrr_add_test(test_rrr_robot_cli cli)
target_link_libraries(test_rrr_robot_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_rrr_robot_cli PRIVATE RRR_ROBOT_EXE="$<TARGET_FILE:rrr_robot>")
add_dependencies(test_rrr_robot_cli rrr_robot)
target_link_libraries(test_rrr_model_cli PRIVATE rrr_description nlohmann_json::nlohmann_json)  # example_robot_data_dir()
target_compile_definitions(test_rrr_model_cli PRIVATE
  RRR_MODEL_EXE="$<TARGET_FILE:rrr_model>"
  RRR_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
add_dependencies(test_rrr_model_cli rrr_model)
rrr_add_test(test_rrr_model_plan planner)  # CasADi's solvers: not under AddressSanitizer (see test_nmpc_planner)
target_compile_definitions(test_rrr_model_plan PRIVATE RRR_MODEL_EXE="$<TARGET_FILE:rrr_model>")
add_dependencies(test_rrr_model_plan rrr_model)

rrr_add_test(test_plant plant)
rrr_add_test(test_plant_friction plant)
rrr_add_test(test_joint_sensors plant)
rrr_add_test(test_flexible_joints plant)
rrr_add_test(test_plant_dynamics plant)
target_include_directories(test_plant_dynamics PRIVATE ${PROJECT_SOURCE_DIR}/core/src)  # white-box: the plant's right-hand side
rrr_add_test(test_trajectory controller)
rrr_add_test(test_task_space_goal controller)
rrr_add_test(test_puma560_ik controller)
rrr_add_test(test_sliding_mode controller)
rrr_add_test(test_adaptive controller)
rrr_add_test(test_dls_ik controller)
target_link_libraries(test_dls_ik PRIVATE rrr_loop)  # the trajectory's pose goals (dls_pose_goal)
target_include_directories(test_dls_ik PRIVATE ${PROJECT_SOURCE_DIR}/controller/loop/src)
rrr_add_test(test_planner_model planner_model)
target_link_libraries(test_planner_model PRIVATE rrr_planner)
rrr_add_test(test_guide_path planner_model)
target_link_libraries(test_guide_path PRIVATE rrr_planner)
rrr_add_test(test_plan_follower planner_model)
target_link_libraries(test_plan_follower PRIVATE rrr_planner_settings)
# CasADi's solvers: dlopen(RTLD_DEEPBIND), which AddressSanitizer cannot run
# (tests/run_sanitized.sh leaves the label out there).
rrr_add_test(test_nmpc_planner planner)
target_link_libraries(test_nmpc_planner PRIVATE rrr_planner)
rrr_add_test(test_guided_planner planner)
target_link_libraries(test_guided_planner PRIVATE rrr_planner)
rrr_add_test(test_planner_thread planner)  # rrr_control's planner thread, through ControlApp
target_link_libraries(test_planner_thread PRIVATE rrr_lcm_bridge)
target_compile_definitions(test_planner_thread PRIVATE RRR_CONFIG_DIR="${RRR_CONFIG_DIR}" RRR_CONTROL_EXE="$<TARGET_FILE:rrr_control>")
add_dependencies(test_planner_thread rrr_control)
rrr_add_test(test_planner_input_decoder lcm)  # planner_goal_t and obstacles_t decoded and validated (no solver)
target_link_libraries(test_planner_input_decoder PRIVATE rrr_lcm_bridge)
target_compile_definitions(test_planner_input_decoder PRIVATE RRR_CONFIG_DIR="${RRR_CONFIG_DIR}")
rrr_add_test(test_planner_lcm planner)  # planner_goal_t, obstacles_t and plan_t over memq, through ControlApp
target_link_libraries(test_planner_lcm PRIVATE rrr_lcm_bridge)
target_compile_definitions(test_planner_lcm PRIVATE RRR_CONFIG_DIR="${RRR_CONFIG_DIR}")

# Loop-level tests use the shipped default configuration.
foreach(t test_arm_interface test_control test_control_loop_alloc test_plant_realism test_tick_derivation test_sliding_mode_loop test_adaptive_loop
        test_friction_compensation test_momentum_observer test_planner_loop)
  if(t STREQUAL "test_control_loop_alloc")
    rrr_add_test(${t} alloc)  # replaces malloc: not under the sanitizers
  else()
    rrr_add_test(${t} loop)
  endif()
  target_link_libraries(${t} PRIVATE rrr_lcm_bridge)
  target_compile_definitions(${t} PRIVATE RRR_DEFAULT_CONFIG="${RRR_DEFAULT_CONFIG}" RRR_PUMA_CONFIG="${RRR_PUMA_CONFIG}")
endforeach()

foreach(t test_adaptive_loop test_control_loop_alloc)
  target_compile_definitions(${t} PRIVATE
    RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG="${RRR_CONFIG_DIR}/puma560_adaptive_payload.json")
endforeach()

rrr_add_test(test_rrr_control_cli cli)
target_link_libraries(test_rrr_control_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_rrr_control_cli PRIVATE
  RRR_CONTROL_EXE="$<TARGET_FILE:rrr_control>"
  RRR_DEFAULT_CONFIG_PATH="${RRR_DEFAULT_CONFIG}"
  RRR_PUMA_CONFIG_PATH="${RRR_PUMA_CONFIG}"
  RRR_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
  RRR_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
add_dependencies(test_rrr_control_cli rrr_control)

# The golden reference is regenerated only by this explicit target.
add_custom_target(regenerate_golden
  COMMAND rrr_control --config ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/golden_scenario.json
          --trace ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_trajectory.csv
  COMMENT "Regenerating tests/golden/golden_trajectory.csv (review the diff before committing)")

# LCM: messages, in-process telemetry and commands (memq://).
foreach(t test_lcm_messages test_lcm_telemetry)
  if(t STREQUAL "test_lcm_telemetry")
    rrr_add_test(${t} memq)
  else()
    rrr_add_test(${t} lcm)
  endif()
  target_link_libraries(${t} PRIVATE rrr_lcm_bridge)
  target_compile_definitions(${t} PRIVATE RRR_DEFAULT_CONFIG="${RRR_DEFAULT_CONFIG}" RRR_PUMA_CONFIG="${RRR_PUMA_CONFIG}"
    RRR_PUMA_ADAPTIVE_PAYLOAD_CONFIG="${RRR_CONFIG_DIR}/puma560_adaptive_payload.json")
endforeach()

rrr_add_test(test_faults faults)
target_link_libraries(test_faults PRIVATE rrr_loop)
target_compile_definitions(test_faults PRIVATE RRR_DEFAULT_CONFIG="${RRR_DEFAULT_CONFIG}" RRR_PUMA_CONFIG="${RRR_PUMA_CONFIG}")

rrr_add_test(test_spsc_ring ring)
target_link_libraries(test_spsc_ring PRIVATE rrr_loop)
rrr_add_test(test_duration_histogram ring)
target_link_libraries(test_duration_histogram PRIVATE rrr_loop)
rrr_add_test(test_trace_writer lcm)
target_link_libraries(test_trace_writer PRIVATE rrr_lcm_bridge)

# The ThreadSanitizer run (run_sanitized.sh thread) runs these groups only, so
# its tree builds only their binaries: target tsan_tests. The label list is
# written for the script, so the groups built and the groups run are one list.
set(RRR_TSAN_LABELS ring loop faults lcm memq)
add_custom_target(tsan_tests)
set(tsan_binaries)
foreach(label ${RRR_TSAN_LABELS})
  get_property(binaries GLOBAL PROPERTY RRR_TEST_BINARIES_${label})
  if(NOT binaries)
    message(FATAL_ERROR "tsan_tests: no test binary carries the label ${label}")
  endif()
  add_dependencies(tsan_tests ${binaries})
  list(APPEND tsan_binaries ${binaries})
endforeach()
set_property(GLOBAL PROPERTY RRR_TSAN_TESTS_LISTED TRUE)
list(JOIN RRR_TSAN_LABELS "|" RRR_TSAN_LABEL_REGEX)
list(JOIN tsan_binaries " " tsan_binaries)
file(WRITE ${CMAKE_BINARY_DIR}/tsan_labels.txt "^(${RRR_TSAN_LABEL_REGEX})$\n")
file(WRITE ${CMAKE_BINARY_DIR}/tsan_binaries.txt "${tsan_binaries}\n")

if(RRR_NESTED)
  return()
endif()

# Cross-process LCM inside a private network namespace (skipped, exit 77,
# where namespaces cannot be created).
add_test(NAME lcm_netns
  COMMAND ${PROJECT_SOURCE_DIR}/tools/netns_run.sh ${CMAKE_CURRENT_SOURCE_DIR}/lcm_netns_run.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(lcm_netns PROPERTIES LABELS "lcm;netns" SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE)

# tools/send_command.py against rrr_control (namespace): trajectory, refused
# ones with their reason, HOLD, STOP, an unanswered command, an emergency stop.
# About 10 s.
add_test(NAME send_command_netns
  COMMAND ${PROJECT_SOURCE_DIR}/tools/netns_run.sh ${CMAKE_CURRENT_SOURCE_DIR}/send_command_run.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(send_command_netns PROPERTIES LABELS "lcm;netns" SKIP_RETURN_CODE 77 TIMEOUT 60 RUN_SERIAL TRUE)

# The planner's LCM inputs and plan_t across processes (namespace):
# tools/send_command.py's goal and obstacles against the RRR planner demo in
# real time, a plan_t subscriber. About 15 s.
add_test(NAME planner_send_netns
  COMMAND ${PROJECT_SOURCE_DIR}/tools/netns_run.sh ${CMAKE_CURRENT_SOURCE_DIR}/planner_send_run.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(planner_send_netns PROPERTIES LABELS "lcm;netns;planner" SKIP_RETURN_CODE 77 TIMEOUT 90 RUN_SERIAL TRUE)

# Two hosts on one segment (two namespaces joined by a veth pair): TTL 1
# carries every tick to the other host, TTL 0 carries none, a command from the
# other host is answered. About 15 s.
add_test(NAME lcm_two_hosts
  COMMAND ${PROJECT_SOURCE_DIR}/tools/netns_run.sh --two-hosts ${CMAKE_CURRENT_SOURCE_DIR}/lcm_two_hosts_run.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(lcm_two_hosts PROPERTIES LABELS "lcm;netns" SKIP_RETURN_CODE 77 TIMEOUT 120 RUN_SERIAL TRUE)

# The robot on the other side of the wire (controller/hardware/README.md):
# rrr_robot on one host, rrr_control --arm lcm on the other; bad commands
# from a third party, kill -9 of each side, a controller restarted against
# the braking robot. About 15 s.
add_test(NAME robot_link_two_hosts
  COMMAND ${PROJECT_SOURCE_DIR}/tools/netns_run.sh --two-hosts ${CMAKE_CURRENT_SOURCE_DIR}/robot_link_run.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(robot_link_two_hosts PROPERTIES LABELS "lcm;netns;hardware" SKIP_RETURN_CODE 77 TIMEOUT 120 RUN_SERIAL TRUE)

# A namespace set-up that fails after the namespaces were made (forced by
# RRR_NETNS_BREAK_SETUP) is a failure (exit 1), not "skipped" (77), in both
# modes; 77 stays for "no namespaces here at all".
add_test(NAME netns_setup_failure_fails
# Skipped only where this test itself cannot make a namespace.
  COMMAND sh -c "[ $(id -u) -eq 0 ] && command -v ip >/dev/null || exit 77; \
for m in '' --two-hosts; do RRR_NETNS_BREAK_SETUP=1 '${PROJECT_SOURCE_DIR}/tools/netns_run.sh' $m true; \
rc=$?; [ $rc -eq 1 ] || { echo \"netns_run $m: exit $rc, expected 1\"; exit 1; }; done")
set_tests_properties(netns_setup_failure_fails PROPERTIES LABELS "netns" SKIP_RETURN_CODE 77 TIMEOUT 30 RUN_SERIAL TRUE)

# The live Foxglove view (namespace): the bridge serves LCM on a Foxglove
# WebSocket; a protocol client checks every topic against the loop's trace.
add_test(NAME foxglove_bridge
  COMMAND ${PROJECT_SOURCE_DIR}/tools/netns_run.sh ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_bridge_run.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(foxglove_bridge PROPERTIES LABELS "lcm;netns" SKIP_RETURN_CODE 77 TIMEOUT 120 RUN_SERIAL TRUE)

# Load and faults over LCM (namespace): 60 s at 1 kHz real time and at 10 kHz
# batch with the logger, logger killed and restarted, a command storm.
add_executable(command_storm command_storm.cpp)
target_link_libraries(command_storm PRIVATE rrr_lcm_types)
set_target_properties(command_storm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME lcm_load
  COMMAND ${PROJECT_SOURCE_DIR}/tools/netns_run.sh ${CMAKE_CURRENT_SOURCE_DIR}/lcm_load_run.sh
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} 60)
set_tests_properties(lcm_load PROPERTIES LABELS "lcm;netns;load" SKIP_RETURN_CODE 77 TIMEOUT 400 RUN_SERIAL TRUE)

# Sanitizers: the whole suite under AddressSanitizer + UndefinedBehaviorSanitizer,
# and the threaded parts (ring, loop, publisher, command server) under
# ThreadSanitizer, each in a build of its own (build/sanitizer-asan/, build/sanitizer-tsan/).
add_test(NAME sanitizer_asan_ubsan
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_sanitized.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/sanitizer-asan address,undefined)
add_test(NAME sanitizer_tsan
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_sanitized.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/sanitizer-tsan thread)
set_tests_properties(sanitizer_asan_ubsan sanitizer_tsan PROPERTIES LABELS "sanitizer" TIMEOUT 1800 RUN_SERIAL TRUE)
# The timeouts guard against a hang, not the time: on a 2-core AMD EPYC VM
# (2026-12-17) the ASan tree's compile alone took 21-27 min with no compiler
# cache, and build plus run went over 1800 s.
set_tests_properties(sanitizer_asan_ubsan PROPERTIES TIMEOUT 3600)

# Fuzzing (libFuzzer, clang), bounded: the configuration parser and the command decoder.
add_test(NAME fuzz_config_and_command
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/fuzz-build 60)
set_tests_properties(fuzz_config_and_command PROPERTIES LABELS "fuzz" TIMEOUT 1200 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)

# lcm-spy can decode our messages: every type of lcm_types/ is in the jar
# and loads against lcm.jar (no display needed).
add_test(NAME lcm_spy_jar_holds_our_types COMMAND ${PROJECT_SOURCE_DIR}/tools/lcm_spy.sh --check)
set_tests_properties(lcm_spy_jar_holds_our_types PROPERTIES LABELS "lcm" ENVIRONMENT "RRR_BUILD_DIR=${CMAKE_BINARY_DIR}")

# The Python tools, through pytest (pinned in .venv): each test's files under
# build/test_tmp/pytest_*/ (--basetemp), no cache in the source tree.
foreach(t test_lcmlog_to_mcap test_rrr_tools test_study test_readme_commands)
  add_test(NAME py_${t}
    COMMAND ${RRR_PYTHON} -m pytest -q -p no:cacheprovider --basetemp=${RRR_TEST_TMP_ROOT}/pytest_${t}
            ${CMAKE_CURRENT_SOURCE_DIR}/${t}.py)
  set_tests_properties(py_${t} PROPERTIES LABELS "tools"
    ENVIRONMENT "RRR_LCM_TYPES=${CMAKE_BINARY_DIR}/lcm_gen;RRR_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()

# Lint of every Python file of tools/ and tests/ (rules in tools/ruff.toml).
get_filename_component(RRR_PY_BIN ${RRR_PYTHON} DIRECTORY)
add_test(NAME py_ruff
  COMMAND ${RRR_PY_BIN}/ruff check --no-cache --config ${PROJECT_SOURCE_DIR}/tools/ruff.toml
          ${PROJECT_SOURCE_DIR}/tools ${PROJECT_SOURCE_DIR}/tests)
set_tests_properties(py_ruff PROPERTIES LABELS "tools")
