cmake_minimum_required(VERSION 3.18)
project(damperlab VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# The static libraries also go into shared objects (the FMU binary).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(DM_WERROR "Treat warnings as errors" OFF)
option(DM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(DM_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(DM_VALGRIND "Register the valgrind memcheck test (label valgrind)" OFF)
if(DM_VALGRIND AND DM_SANITIZE)
  message(FATAL_ERROR "DM_VALGRIND=ON and DM_SANITIZE=ON do not mix")
endif()
add_compile_options(-Wall -Wextra)
if(DM_WERROR)
  add_compile_options(-Werror)
endif()
if(DM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DM_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DM_FUZZ=ON needs clang (libFuzzer): configure with "
                        "CC=clang in a fresh build directory")
  endif()
  # Everything instrumented for coverage and checked by ASan + UBSan; only
  # the fuzz targets link libFuzzer's main (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# POSIX + XSI (strdup, clock_gettime, mkstemp, getline, M_PI) in strict C11.
add_compile_definitions(_XOPEN_SOURCE=700)

find_package(SUNDIALS 6 REQUIRED COMPONENTS ida sunlinsolklu sunmatrixsparse
             sunlinsoldense sunmatrixdense nvecserial)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_path(SUITESPARSE_INCLUDE_DIR klu.h btf.h PATH_SUFFIXES suitesparse
          REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
find_library(BTF_LIBRARY btf REQUIRED)
find_library(M_LIBRARY m REQUIRED)

add_library(damperlab STATIC
  core/dm_error.c
  core/dm_units.c
  core/dm_csv.c
  core/dm_yaml.c
  core/dm_strmap.c
  core/dm_registry.c
  core/dm_signal.c
  core/dm_composite.c
  core/dm_model.c
  core/dm_domain.c
  core/dm_netlist.c
  core/dm_dae.c
  core/dm_probe.c
  core/dm_solver.c
  core/dm_nvector.c
  core/dm_numfmt.c
  core/dm_plugin.c
  core/dm_expr.c
  core/dm_eqtype.c
  core/dm_file.c
  core/dm_record.c
  core/dm_hyst.c
  core/dm_smooth.c
  core/dm_sim.c)
# The vector loops IDA runs every step: vectorized (element-wise, so the
# results are the same; reductions keep their order without -ffast-math).
set_source_files_properties(core/dm_nvector.c PROPERTIES COMPILE_OPTIONS -O3)
target_include_directories(damperlab PUBLIC core
                           PRIVATE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(damperlab PUBLIC
  SUNDIALS::ida SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse
  SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense SUNDIALS::nvecserial
  PkgConfig::YAML ${KLU_LIBRARY} ${BTF_LIBRARY} ${M_LIBRARY} ${CMAKE_DL_LIBS})

# Built-in components: a separate library so that the engine never depends
# on a component (the CLI joins them through the registry).
file(GLOB DM_COMPONENT_SOURCES CONFIGURE_DEPENDS components/*.c)
add_library(damperlab_components STATIC ${DM_COMPONENT_SOURCES})
target_include_directories(damperlab_components PUBLIC components)
target_link_libraries(damperlab_components PUBLIC damperlab)

# Learning from measured data (fit, diagnose): on GSL's least squares.
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
find_package(Threads REQUIRED)
file(GLOB DM_ANALYSIS_SOURCES CONFIGURE_DEPENDS analysis/*.c)
add_library(damperlab_analysis STATIC ${DM_ANALYSIS_SOURCES})
target_include_directories(damperlab_analysis PUBLIC analysis)
target_link_libraries(damperlab_analysis PUBLIC damperlab_components
                      PkgConfig::GSL Threads::Threads)

add_executable(damper cli/main.c cli/cli_common.c cli/cli_args.c cli/cli_run.c
               cli/cli_check.c cli/cli_list.c cli/cli_stack.c
               cli/cli_regress.c cli/cli_sweep.c cli/cli_svg.c
               cli/cli_pool.c cli/cli_signal.c cli/cli_resdir.c cli/cli_bench.c
               cli/cli_fit.c cli/cli_diagnose.c cli/cli_diag_out.c
               cli/cli_diag_report.c cli/cli_fmu.c fmu/fmu_export.c
               fmu/fmu_desc.c)
# FMU export writes its archive with libzip.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
target_include_directories(damper PRIVATE fmu)
target_link_libraries(damper PRIVATE damperlab_analysis Threads::Threads
                      PkgConfig::LIBZIP)
target_compile_definitions(damper PRIVATE
                           DM_VERSION="${PROJECT_VERSION}")
# Plugins call back into the engine (dm_signal_eval, dm_builder_depends).
set_target_properties(damper PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${CMAKE_BINARY_DIR} ENABLE_EXPORTS ON)

# Installed: the CLI and the headers a plugin builds against, with a CMake
# package so that `find_package(damperlab)` gives the target
# damperlab::plugin (include directories only: a plugin's calls into the
# engine are resolved by the damper executable that loads it).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The FMU binary (docs/fmu.md): FMI 2.0 Co-Simulation on the prepared
# simulation, one shared object for every exported model, which `damper
# fmu` packs as binaries/linux64/<modelIdentifier>.so. It exports only the
# fmi2 functions (fmu/fmu.map) and links dynamically to the system's
# SUNDIALS, KLU and libyaml.
add_library(damperlab_fmu MODULE fmu/fmu_runtime.c fmu/fmu_desc.c)
target_link_libraries(damperlab_fmu PRIVATE damperlab_components
                      Threads::Threads)
set_target_properties(damperlab_fmu PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
  C_VISIBILITY_PRESET hidden
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fmu/fmu.map
  # FMI 2.0, section 2.3: shared objects an FMU binary loads are found
  # next to it
  BUILD_WITH_INSTALL_RPATH ON INSTALL_RPATH "$ORIGIN")
target_link_options(damperlab_fmu PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/fmu/fmu.map)
if(NOT DM_SANITIZE AND NOT DM_FUZZ)
  target_link_options(damperlab_fmu PRIVATE -Wl,--no-undefined)
endif()
add_dependencies(damper damperlab_fmu)
file(RELATIVE_PATH DM_FMU_RUNTIME_REL /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${CMAKE_INSTALL_LIBDIR}/damperlab/damperlab_fmu.so)
target_compile_definitions(damper PRIVATE
                           DM_FMU_RUNTIME_REL="${DM_FMU_RUNTIME_REL}")
install(TARGETS damperlab_fmu
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/damperlab)
add_library(damperlab_plugin INTERFACE)
target_include_directories(damperlab_plugin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/damperlab>)
set_target_properties(damperlab_plugin PROPERTIES EXPORT_NAME plugin)
install(TARGETS damper RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS damperlab_plugin EXPORT damperlabTargets)
install(FILES core/dm_component.h core/dm_error.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/damperlab)
install(EXPORT damperlabTargets NAMESPACE damperlab::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/damperlab)
configure_package_config_file(cmake/damperlabConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/damperlabConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/damperlab)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/damperlabConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/damperlabConfig.cmake
        ${CMAKE_CURRENT_BINARY_DIR}/damperlabConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/damperlab)

enable_testing()
add_subdirectory(tests)
if(DM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
