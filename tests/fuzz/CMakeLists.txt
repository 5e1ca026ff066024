# libFuzzer targets (configure with clang and -DRRR_FUZZ=ON; tests/run_fuzz.sh does).
foreach(f fuzz_config fuzz_command)
  add_executable(${f} ${f}.cpp)
  target_compile_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${f} PRIVATE rrr_lcm_bridge)
  set_target_properties(${f} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
