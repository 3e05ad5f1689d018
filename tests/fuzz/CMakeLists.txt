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

# The targets of the second round (issue 11): the command line's values,
# plugin tables, the SVG writer and the data reader of fit. They need the
# CLI's sources or the analysis library.
set(DM_FUZZ_CLI ${CMAKE_SOURCE_DIR}/cli)
add_executable(fuzz_args fuzz_args.c ${DM_FUZZ_CLI}/cli_args.c
               ${DM_FUZZ_CLI}/cli_fit.c ${DM_FUZZ_CLI}/cli_common.c
               ${DM_FUZZ_CLI}/cli_signal.c ${DM_FUZZ_CLI}/cli_progress.c)
add_executable(fuzz_plugin fuzz_plugin.c)
add_executable(fuzz_svg fuzz_svg.c ${DM_FUZZ_CLI}/cli_svg.c ${DM_FUZZ_CLI}/cli_sha256.c
               ${DM_FUZZ_CLI}/cli_common.c)
add_executable(fuzz_data fuzz_data.c)
foreach(target args plugin svg data)
  target_include_directories(fuzz_${target} PRIVATE ${DM_FUZZ_CLI})
  target_link_libraries(fuzz_${target} PRIVATE damperlab_analysis
                        dm_fuzz_tmp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                        ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
