cmake_minimum_required(VERSION 3.18)
project(damperlab VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
include(GNUInstallDirs)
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
find_package(Threads REQUIRED)

# Position-independent objects: the static libraries (for the CLI and the
# tests) and libdamperlab.so (and an FMU) are made from the same objects.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# The version header (dm_version.h), generated from the project version.
configure_file(core/dm_version.h.in ${PROJECT_BINARY_DIR}/include/dm_version.h
               @ONLY)

add_library(damperlab STATIC
  core/dm_version.c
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
  core/dm_fixed.c
  core/dm_nvector.c
  core/dm_numfmt.c
  core/dm_pool.c
  core/dm_dist.c
  core/dm_plugin.c
  core/dm_expr.c
  core/dm_eqtype.c
  core/dm_file.c
  core/dm_record.c
  core/dm_hyst.c
  core/dm_smooth.c
  core/dm_ichint.c
  core/dm_sim.c)
# The vector loops IDA runs every step: vectorized (element-wise, so the
# results are the same; reductions keep their order without -ffast-math).
set_source_files_properties(core/dm_nvector.c PROPERTIES COMPILE_OPTIONS -O3)
target_include_directories(damperlab PUBLIC core ${PROJECT_BINARY_DIR}/include
                           PRIVATE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(damperlab PUBLIC
  SUNDIALS::ida SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse
  SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense SUNDIALS::nvecserial
  PkgConfig::YAML ${KLU_LIBRARY} ${BTF_LIBRARY} ${M_LIBRARY} ${CMAKE_DL_LIBS}
  Threads::Threads)

# Built-in components: a separate library so that the engine never depends
# on a component (the CLI joins them through the registry).
file(GLOB DM_COMPONENT_SOURCES CONFIGURE_DEPENDS components/*.c)
add_library(damperlab_components STATIC ${DM_COMPONENT_SOURCES})
target_include_directories(damperlab_components PUBLIC components)
target_link_libraries(damperlab_components PUBLIC damperlab)

# Learning from measured data (fit, diagnose): on GSL's least squares.
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
file(GLOB DM_ANALYSIS_SOURCES CONFIGURE_DEPENDS analysis/*.c)
add_library(damperlab_analysis STATIC ${DM_ANALYSIS_SOURCES})
target_include_directories(damperlab_analysis PUBLIC analysis)
target_link_libraries(damperlab_analysis PUBLIC damperlab_components
                      PkgConfig::GSL Threads::Threads)

# A sweep's runs across processes (mpirun; docs/scaling.md): the MPI
# transport of dm_dist in a library of its own that only the damper program
# links, so that libdamperlab.so, the Python module and the FMU never load
# MPI. Without MPI found (Debian: libopenmpi-dev), `mpirun damper` is
# refused with a message saying so.
option(DM_MPI "Share a sweep's runs among MPI processes when MPI is found" ON)
if(DM_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(MPI_C_FOUND)
  add_library(damperlab_mpi STATIC core/dm_mpi.c)
  target_link_libraries(damperlab_mpi PUBLIC damperlab PRIVATE MPI::MPI_C)
  message(STATUS "MPI ${MPI_C_VERSION}: damper sweep shares its runs under mpirun")
else()
  add_library(damperlab_mpi STATIC core/dm_mpi_none.c)
  target_link_libraries(damperlab_mpi PUBLIC damperlab)
  message(STATUS "MPI not found (Debian: libopenmpi-dev openmpi-bin): "
                 "damper sweep runs in one process")
endif()

# The libraries' symbols are hidden: only what the public headers mark
# DM_API (core/dm_export.h) is exported, from libdamperlab.so and, for the
# plugins it loads, from the damper executable.
set_target_properties(damperlab damperlab_components damperlab_analysis
                      damperlab_mpi PROPERTIES C_VISIBILITY_PRESET hidden)

# libdamperlab.so: the engine, the built-in components and the analysis in
# one shared library with a versioned SONAME (libdamperlab.so.0), from the
# objects of the three static libraries. Its public header is
# core/damperlab.h (docs/api.md).
add_library(damperlab_shared SHARED $<TARGET_OBJECTS:damperlab>
            $<TARGET_OBJECTS:damperlab_components>
            $<TARGET_OBJECTS:damperlab_analysis>)
set_target_properties(damperlab_shared PROPERTIES
  OUTPUT_NAME damperlab EXPORT_NAME damperlab
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_libraries(damperlab_shared PRIVATE
  SUNDIALS::ida SUNDIALS::sunlinsolklu SUNDIALS::sunmatrixsparse
  SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense SUNDIALS::nvecserial
  PkgConfig::YAML PkgConfig::GSL Threads::Threads ${KLU_LIBRARY}
  ${BTF_LIBRARY} ${M_LIBRARY} ${CMAKE_DL_LIBS})
target_include_directories(damperlab_shared INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/core>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/components>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/damperlab>)
if(NOT DM_SANITIZE AND NOT DM_FUZZ)
  # Every symbol resolved when the library is linked (the sanitizers'
  # runtimes are resolved by the program instead).
  target_link_options(damperlab_shared PRIVATE -Wl,--no-undefined)
endif()

add_executable(damper cli/main.c cli/cli_common.c cli/cli_args.c cli/cli_run.c
               cli/cli_check.c cli/cli_list.c cli/cli_stack.c
               cli/cli_regress.c cli/cli_sweep.c cli/cli_svg.c cli/cli_sha256.c
               cli/cli_frf.c
               cli/cli_pool.c cli/cli_signal.c cli/cli_resdir.c cli/cli_bench.c
               cli/cli_fit.c cli/cli_diagnose.c cli/cli_diag_out.c
               cli/cli_diag_report.c cli/cli_out.c cli/cli_mat.c
               cli/cli_fmu.c cli/cli_progress.c cli/cli_mpi.c fmu/fmu_export.c
               fmu/fmu_desc.c)
# Results as MATLAB files (damper run -o OUT.mat): libmatio; FMU export
# writes its archive with libzip.
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
target_include_directories(damper PRIVATE fmu cli)
target_link_libraries(damper PRIVATE damperlab_analysis damperlab_mpi
                      Threads::Threads
                      PkgConfig::MATIO PkgConfig::LIBZIP)
# --version names the KLU it was built with (klu.h)
target_include_directories(damper PRIVATE ${SUITESPARSE_INCLUDE_DIR})
# Plugins call back into the engine (dm_signal_eval, dm_builder_depends).
set_target_properties(damper PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${CMAKE_BINARY_DIR} ENABLE_EXPORTS ON)

# Installed: the CLI, libdamperlab.so, the public headers (under
# include/damperlab/), a pkg-config file (damperlab.pc) and a CMake package:
# `find_package(damperlab)` gives damperlab::damperlab (the library) and
# damperlab::plugin (include directories only: a plugin's calls into the
# engine are resolved by the program that loads it).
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
# the manual page and the bash completion
install(FILES docs/damper.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES scripts/damper.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME damper)
# The Python module (ctypes on libdamperlab.so; docs/python.md), where
# Debian's python3 looks: PREFIX/lib/python3/dist-packages.
install(DIRECTORY python/damperlab
        DESTINATION lib/python3/dist-packages
        PATTERN "__pycache__" EXCLUDE)
install(TARGETS damperlab_plugin EXPORT damperlabTargets)
install(TARGETS damperlab_shared EXPORT damperlabTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The public headers: damperlab.h and exactly what it includes (each
# compiles on its own: tests/install/test_install.sh).
set(DM_PUBLIC_HEADERS core/damperlab.h core/dm_export.h core/dm_error.h
    core/dm_component.h core/dm_sim.h components/dm_builtin_register.h
    ${PROJECT_BINARY_DIR}/include/dm_version.h)
install(FILES ${DM_PUBLIC_HEADERS}
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/damperlab)
# pkg-config: relative to where the file is installed (${pcfiledir}), so
# that `cmake --install build --prefix DIR` needs no reconfiguration.
file(RELATIVE_PATH DM_PC_TO_PREFIX
     /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR
   IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(DM_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  string(REGEX REPLACE "/$" "" DM_PC_TO_PREFIX "${DM_PC_TO_PREFIX}")
  set(DM_PC_PREFIX "\${pcfiledir}/${DM_PC_TO_PREFIX}")
endif()
configure_file(cmake/damperlab.pc.in ${PROJECT_BINARY_DIR}/damperlab.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/damperlab.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(EXPORT damperlabTargets NAMESPACE damperlab::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/damperlab)
# The component ABI, for the package (damperlab_ABI_VERSION = major.minor).
file(STRINGS core/dm_component.h DM_ABI_LINES
     REGEX "^#define DM_ABI_(MAJOR|MINOR) [0-9]+$")
string(REGEX REPLACE ".*DM_ABI_MAJOR ([0-9]+).*" "\\1" DM_ABI_MAJOR
       "${DM_ABI_LINES}")
string(REGEX REPLACE ".*DM_ABI_MINOR ([0-9]+).*" "\\1" DM_ABI_MINOR
       "${DM_ABI_LINES}")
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
