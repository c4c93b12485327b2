cmake_minimum_required(VERSION 3.25)
project(kiwidrive
  VERSION 0.2.0
  DESCRIPTION "Model and simulation of the three-omni-wheel (Kiwi) drivetrain"
  LANGUAGES C)

include(GNUInstallDirs)
include(GenerateExportHeader)
include(CMakePackageConfigHelpers)

option(KIWI_DEVELOPER "Developer build: a wide warning set, warnings as errors" OFF)
option(KIWI_BUILD_TESTS "Build the cmocka test suite" ON)
option(KIWI_BUILD_CLI "Build the kiwi command-line program" ON)
option(KIWI_MPI "kiwi sweep across MPI ranks (Debian: libopenmpi-dev)" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
find_library(KIWI_LIBM m)
# SLICOT (Fortran 77; Debian ships no pkg-config file for it). Its shared
# library brings libgfortran along by itself. Debian's SLICOT is GPL-2+:
# a binary that links it is covered by the GPL (README, "Licences").
# -DKIWI_SLICOT=OFF builds the library without it: the functions that need
# it return KIWI_EUNAVAILABLE (kiwi_build_has, docs/embedded.md).
option(KIWI_SLICOT "Link SLICOT (GPL-2+): zeros, Riccati designs, placement, norms, subspace identification" ON)
if(KIWI_SLICOT)
  find_library(KIWI_SLICOT_LIBRARY slicot REQUIRED)
  set(KIWI_SLICOT_LINK ${KIWI_SLICOT_LIBRARY})
  set(KIWI_PC_SLICOT " -lslicot")
else()
  set(KIWI_SLICOT_LINK "")
  set(KIWI_PC_SLICOT "")
  message(STATUS "libkiwidrive: built without SLICOT (-DKIWI_SLICOT=OFF)")
endif()
# SUNDIALS (CVODE, serial vectors, dense matrix and solver) by its CMake
# package, as Debian's libsundials-dev installs it.
find_package(SUNDIALS REQUIRED)
# kiwi_live's locks (POSIX threads)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)
pkg_check_modules(LAPACK REQUIRED IMPORTED_TARGET lapack)
# BLAS itself (dgemm, ztrsm): lapack.pc lists it only for static links
pkg_check_modules(BLAS REQUIRED IMPORTED_TARGET blas)
# cminpack (Debian libcminpack-dev): Levenberg-Marquardt for kiwi_fit
pkg_check_modules(CMINPACK REQUIRED IMPORTED_TARGET cminpack)


# Sanitized builds of everything (library, CLI, tests, examples):
#   -DKIWI_SANITIZE=address,undefined   memory errors, leaks, UB
#   -DKIWI_SANITIZE=thread              data races (needs -DKIWI_CLONES=OFF)
# A finding stops the program (no recovery), so that a test fails on it.
set(KIWI_SANITIZE "" CACHE STRING
  "Build with -fsanitize=<list> (address,undefined or thread); empty: none")
if(KIWI_SANITIZE)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "KIWI_SANITIZE needs GCC or Clang")
  endif()
  add_compile_options(-fsanitize=${KIWI_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${KIWI_SANITIZE})
endif()

# libFuzzer harnesses (tests/fuzz), with Clang: coverage instrumentation
# for everything, and fuzz_<name> programs linked to libFuzzer.
option(KIWI_FUZZ "Build the libFuzzer harnesses (Clang only)" OFF)
if(KIWI_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "KIWI_FUZZ needs Clang (CC=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# A command that runs every test program (and every kiwi the CLI tests
# start) under it, e.g. valgrind:
#   -DKIWI_TEST_LAUNCHER="valgrind;--leak-check=full;--error-exitcode=1"
set(KIWI_TEST_LAUNCHER "" CACHE STRING
  "Command (a CMake list) that runs each test program, e.g. valgrind")

# Warnings for every target of this project (not for consumers).
add_library(kiwi_warnings INTERFACE)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kiwi_warnings INTERFACE -Wall -Wextra -Wpedantic)
  if(KIWI_DEVELOPER)
    target_compile_options(kiwi_warnings INTERFACE
      -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wvla
      -Wdouble-promotion -Wconversion -Wformat=2 -Wundef -Wcast-qual)
  endif()
endif()

set(KIWI_SOURCES
  # one folder a layer; which layer may include from which is stated once,
  # in .ci/layers (USES), and checked there
  src/core/core_kinematics.c
  src/core/core_law.c
  src/core/core_lti.c
  src/core/core_odometry.c
  src/numeric/balance.c
  src/numeric/bode_points.c
  src/numeric/slicot_guard.c
  src/numeric/dense.c
  src/numeric/expm.c
  src/numeric/logm.c
  src/numeric/staircase.c
  src/lti/connect.c
  src/lti/lti.c
  src/lti/lti_json.c
  src/lti/matrix_expm.c
  src/lti/lti_json_write.c
  src/params/params.c
  src/params/params_load.c
  src/params/params_parse.c
  src/params/params_table.c
  src/params/params_layout.c
  src/model/kinematics.c
  src/model/mass_matrix.c
  src/model/model.c
  src/model/layout.c
  src/model/layout_model.c
  src/analysis/analysis.c
  src/analysis/channel.c
  src/analysis/dc_gain.c
  src/analysis/frequency.c
  src/analysis/frequency_range.c
  src/analysis/crossings.c
  src/analysis/margin.c
  src/analysis/norm.c
  src/analysis/poles.c
  src/analysis/modal_response.c
  src/analysis/response.c
  src/analysis/structure.c
  src/analysis/transfer.c
  src/analysis/zeros.c
  src/design/antiwindup.c
  src/design/design.c
  src/design/kalman.c
  src/design/lqg.c
  src/design/lqi.c
  src/design/lqr.c
  src/design/place.c
  src/design/riccati.c
  src/sampling/assemble.c
  src/sampling/c2d_matched.c
  src/sampling/c2d_methods.c
  src/sampling/d2c.c
  src/sampling/sampling.c
  src/design/control_laws.c
  src/design/body_law.c
  src/discrete/controller.c
  src/discrete/responses.c
  src/discrete/step_plan.c
  src/discrete/stepper.c
  src/discrete/plan_apply.c
  src/discrete/batch.c
  src/sim/cvode_session.c
  src/sim/driver.c
  src/sim/extended.c
  src/sim/layout_plant.c
  src/sim/floor.c
  src/sim/fleet.c
  src/sim/live.c
  src/sim/loop.c
  src/sim/plant_cvode.c
  src/sim/responses.c
  src/sim/simulate.c
  src/ident/measurement.c
  src/ident/measurement_hampel.c
  src/ident/run.c
  src/ident/run_loop.c
  src/ident/run_drive.c
  src/ident/run_video.c
  src/ident/run_pose.c
  src/ident/fit.c
  src/ident/fit_residuals.c
  src/ident/subspace.c
  src/ident/run_system.c
  src/sweep/counter_rng.c
  src/sweep/metrics.c
  src/sweep/spec.c
  src/sweep/sweep.c)
if(NOT KIWI_SLICOT)
  list(APPEND KIWI_SOURCES src/numeric/slicot_absent.c)
endif()

set(KIWI_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include)
configure_file(include/kiwi/version.h.in ${KIWI_GENERATED_INCLUDE}/kiwi/version.h @ONLY)

# src/base, compiled once (position independent, hidden but for its
# KIWI_EXPORT functions) and shared by both libraries, the kiwi program
# and the tests and fuzzers that use its private helpers.
add_library(kiwi_base OBJECT
  src/base/blas.c
  src/base/buffer.c
  src/base/decimal.c
  src/base/file_read.c
  src/base/grid.c
  src/base/json.c
  src/base/json_write.c
  src/base/open_regular.c
  src/base/parallel.c
  src/base/quote.c
  src/base/status.c
  src/base/version.c)
target_include_directories(kiwi_base
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include
         ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_target_properties(kiwi_base PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden)
target_link_libraries(kiwi_base PRIVATE kiwi_warnings)
if(KIWI_SLICOT)
  target_compile_definitions(kiwi_base PRIVATE KIWI_HAVE_SLICOT)
endif()
target_link_libraries(kiwi_base INTERFACE Threads::Threads ${CMAKE_DL_LIBS})

# The shared library: only KIWI_EXPORT symbols are visible.
add_library(kiwi SHARED ${KIWI_SOURCES} $<TARGET_OBJECTS:kiwi_base>)
add_library(kiwi::kiwi ALIAS kiwi)
# KIWI_BEGIN_DECLS / KIWI_END_DECLS: C linkage for C++ callers, one macro
# pair instead of an extern "C" block in every header
set(KIWI_DECLS_MACROS [=[
#ifdef __cplusplus
#define KIWI_BEGIN_DECLS extern "C" {
#define KIWI_END_DECLS }
#else
#define KIWI_BEGIN_DECLS
#define KIWI_END_DECLS
#endif
]=])
generate_export_header(kiwi
  BASE_NAME KIWI
  EXPORT_MACRO_NAME KIWI_EXPORT
  STATIC_DEFINE KIWI_STATIC_DEFINE
  CUSTOM_CONTENT_FROM_VARIABLE KIWI_DECLS_MACROS
  EXPORT_FILE_NAME ${KIWI_GENERATED_INCLUDE}/kiwi/export.h)
# the soname moves with every ABI break: the major version, or for 0.x the
# minor one (as .ci/abi-check and abi/VERSION count them)
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(KIWI_SOVERSION 0.${PROJECT_VERSION_MINOR})
else()
  set(KIWI_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set_target_properties(kiwi PROPERTIES
  OUTPUT_NAME kiwidrive
  VERSION ${PROJECT_VERSION}
  SOVERSION ${KIWI_SOVERSION}
  C_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  EXPORT_NAME kiwi)

# The static library: the same sources, the export macro empty.
add_library(kiwi_static STATIC ${KIWI_SOURCES} $<TARGET_OBJECTS:kiwi_base>)
add_library(kiwi::kiwi_static ALIAS kiwi_static)
target_compile_definitions(kiwi_static PUBLIC KIWI_STATIC_DEFINE)
set_target_properties(kiwi_static PROPERTIES
  OUTPUT_NAME kiwidrive
  C_VISIBILITY_PRESET hidden
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME kiwi_static)

option(KIWI_CLONES "AVX2 clones of the hot loops, chosen at load time (OFF for ThreadSanitizer)" ON)
if(KIWI_CLONES AND KIWI_SANITIZE MATCHES "thread")
  # TSan's runtime starts after the ifunc resolvers of target_clones run,
  # and crashes on them.
  message(FATAL_ERROR "-DKIWI_SANITIZE=thread needs -DKIWI_CLONES=OFF")
endif()
foreach(target kiwi kiwi_static)
  target_include_directories(${target}
    PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${KIWI_GENERATED_INCLUDE}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE src)
  target_link_libraries(${target} PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial
    SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixsparse
    SUNDIALS::sunlinsolklu ${KIWI_SLICOT_LINK} PkgConfig::LAPACKE
    PkgConfig::LAPACK PkgConfig::BLAS PkgConfig::CMINPACK Threads::Threads
    $<BUILD_INTERFACE:kiwi_warnings>)
  if(KIWI_LIBM)
    target_link_libraries(${target} PRIVATE ${KIWI_LIBM})
  endif()
  if(NOT KIWI_CLONES)
    target_compile_definitions(${target} PRIVATE KIWI_NO_CLONES)
  endif()
  if(KIWI_SLICOT)
    target_compile_definitions(${target} PRIVATE KIWI_HAVE_SLICOT)
  endif()
endforeach()

if(KIWI_BUILD_CLI)
  add_subdirectory(src/cli)
endif()

option(KIWI_BUILD_EXAMPLES "Build the example programs" ON)
option(KIWI_BUILD_BENCH "Build the benchmark programs" ON)

if(KIWI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KIWI_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(KIWI_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The Python package (python/, docs/python.md), when Python 3 with cffi and
# NumPy is there (Debian: python3-cffi python3-numpy python3-dev; pytest
# and SciPy for its tests).
option(KIWI_BUILD_PYTHON "Build the Python package kiwidrive in the build tree" ON)
if(KIWI_BUILD_PYTHON AND NOT KIWI_SANITIZE AND NOT KIWI_TEST_LAUNCHER)
  # The first python3 on PATH may be one without Debian's packages (a
  # pyenv or conda one): take the first candidate that imports cffi and
  # NumPy, Debian's /usr/bin/python3 last, unless the caller chose one.
  if(NOT Python3_EXECUTABLE)
    find_program(KIWI_PATH_PYTHON3 NAMES python3 NO_CACHE)
    foreach(candidate IN ITEMS ${KIWI_PATH_PYTHON3} /usr/bin/python3)
      if(EXISTS "${candidate}")
        execute_process(COMMAND "${candidate}" -c "import cffi, numpy"
          RESULT_VARIABLE KIWI_CANDIDATE_IMPORTS OUTPUT_QUIET ERROR_QUIET)
        if(KIWI_CANDIDATE_IMPORTS EQUAL 0)
          set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH
              "Python 3 interpreter for the kiwidrive package")
          break()
        endif()
      endif()
    endforeach()
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  set(KIWI_PYTHON_READY OFF)
  if(Python3_FOUND)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import cffi, numpy"
      RESULT_VARIABLE KIWI_PYTHON_IMPORTS OUTPUT_QUIET ERROR_QUIET)
    if(KIWI_PYTHON_IMPORTS EQUAL 0)
      set(KIWI_PYTHON_READY ON)
    endif()
  endif()
  if(KIWI_PYTHON_READY)
    add_subdirectory(python)
  else()
    message(STATUS "kiwidrive (Python): not built; it needs Python 3 with "
                   "cffi and NumPy (Debian: python3-cffi python3-numpy "
                   "python3-dev)")
  endif()
endif()

# ---- installation: library, headers, CMake package, pkg-config file ------
# Two export sets: the shared library's, whose headers and link interface
# expose no dependency (a consumer needs no SUNDIALS or LAPACK development
# files), and the static library's, which carries them all.
install(TARGETS kiwi EXPORT kiwiTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS kiwi_static EXPORT kiwiStaticTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/kiwi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/kiwi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.h")
install(FILES ${KIWI_GENERATED_INCLUDE}/kiwi/export.h
              ${KIWI_GENERATED_INCLUDE}/kiwi/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kiwi)
install(DIRECTORY params/ DESTINATION ${CMAKE_INSTALL_DATADIR}/kiwi/params
  FILES_MATCHING PATTERN "*.csv")

set(KIWI_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/kiwi)
install(EXPORT kiwiTargets NAMESPACE kiwi:: DESTINATION ${KIWI_CMAKE_DIR})
install(EXPORT kiwiStaticTargets NAMESPACE kiwi:: DESTINATION ${KIWI_CMAKE_DIR})
configure_package_config_file(cmake/kiwiConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/kiwiConfig.cmake
  INSTALL_DESTINATION ${KIWI_CMAKE_DIR})
# a 0.x minor may break the API (as the soname says), so 0.x asks for the
# same minor; from 1.0 on, the same major
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(KIWI_PACKAGE_COMPATIBILITY SameMinorVersion)
else()
  set(KIWI_PACKAGE_COMPATIBILITY SameMajorVersion)
endif()
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kiwiConfigVersion.cmake
  COMPATIBILITY ${KIWI_PACKAGE_COMPATIBILITY})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kiwiConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/kiwiConfigVersion.cmake
  DESTINATION ${KIWI_CMAKE_DIR})

# The .pc file finds its prefix from its own place, so that an install with
# `cmake --install --prefix` elsewhere works too.
file(RELATIVE_PATH KIWI_PC_UP "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
string(REGEX REPLACE "/$" "" KIWI_PC_UP "${KIWI_PC_UP}")
set(KIWI_PC_PREFIX "\${pcfiledir}/${KIWI_PC_UP}")
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(KIWI_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
else()
  set(KIWI_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(KIWI_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(KIWI_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(kiwi.pc.in ${CMAKE_CURRENT_BINARY_DIR}/kiwi.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kiwi.pc
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- the API reference (Doxygen): cmake --build build --target docs -----
# Fails on any warning: an undocumented public symbol, field, enum value,
# macro or parameter (docs/api/Doxyfile.in).
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(KIWI_DOCS_OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/docs/api)
  configure_file(docs/api/Doxyfile.in ${KIWI_DOCS_OUTPUT}/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${KIWI_DOCS_OUTPUT}
    COMMAND ${DOXYGEN_EXECUTABLE} ${KIWI_DOCS_OUTPUT}/Doxyfile
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "API reference into ${KIWI_DOCS_OUTPUT}/html"
    VERBATIM)
  option(KIWI_INSTALL_DOCS "Install the API reference (needs the docs target built)" OFF)
  if(KIWI_INSTALL_DOCS)
    install(DIRECTORY ${KIWI_DOCS_OUTPUT}/html/
      DESTINATION ${CMAKE_INSTALL_DOCDIR}/api)
  endif()
endif()
