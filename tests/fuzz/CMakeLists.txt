# libFuzzer targets (DM_FUZZ=ON, clang): `make fuzz` builds and runs them.
# The same entry points are replayed over corpus/ and regress/ without
# libFuzzer by the normal test suite (tests/CMakeLists.txt).
add_library(dm_fuzz_tmp STATIC fuzz_tmp.c)
foreach(target model units csv expr set eqtype)
  add_executable(fuzz_${target} fuzz_${target}.c)
  target_link_libraries(fuzz_${target} PRIVATE damperlab_components
                        dm_fuzz_tmp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
