# Catch2 suite through CTest. One test binary per unit under test; every
# test case becomes a CTest entry labelled with its group, so a group runs
# alone with `ctest -L <label>`.
include(Catch)

function(rrr_add_test name label)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain rrr_core)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES LABELS "${label}")
endfunction()

rrr_add_test(test_rotation kinematics)
rrr_add_test(test_transform kinematics)
rrr_add_test(test_dh_chain kinematics)
rrr_add_test(test_puma560 kinematics)
rrr_add_test(test_rrr_parameters dynamics)
rrr_add_test(test_rrr_dynamics dynamics)

rrr_add_test(test_rrr_model_cli cli)
target_link_libraries(test_rrr_model_cli PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_rrr_model_cli PRIVATE
  RRR_MODEL_EXE="$<TARGET_FILE:rrr_model>"
  RRR_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
add_dependencies(test_rrr_model_cli rrr_model)
