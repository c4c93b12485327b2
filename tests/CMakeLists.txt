pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

set(KIWI_TEST_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${KIWI_TEST_TMP})

# One cmocka program per public header, named after it (test_lti.c for
# kiwi/lti.h), and the concern tests that cut across headers in concern/
# (threads, edge cases, energy, numerics); each linked to the shared
# library as a consumer would (the static one is exercised by the
# consumer test).
set(KIWI_UNIT_TESTS
  test_status
  test_measurement
  test_measurement_hampel
  test_fit
  test_run_loop
  test_run_pose
  test_run_layout
  test_run_drive
  test_subspace
  test_sweep
  test_params
  test_params_errors
  test_kinematics
  test_layout
  test_mass_matrix
  test_model
  test_lti
  test_connect
  test_structure
  test_poles
  test_zeros
  test_transfer
  test_frequency
  test_lti_json
  test_sampling
  test_simulate
  test_sim_events
  test_extended
  test_live
  test_fleet
  test_design
  test_margin
  test_norm
  test_loop
  test_core)
set(KIWI_CONCERN_TESTS
  test_build_features
  test_energy
  test_edge_cases
  test_numerics
  test_threads)

foreach(name ${KIWI_UNIT_TESTS} ${KIWI_CONCERN_TESTS})
  if(name IN_LIST KIWI_CONCERN_TESTS)
    add_executable(${name} concern/${name}.c)
  else()
    add_executable(${name} ${name}.c)
  endif()
  target_link_libraries(${name} PRIVATE kiwi PkgConfig::CMOCKA PkgConfig::LAPACKE
    kiwi_warnings ${KIWI_LIBM})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_CURRENT_SOURCE_DIR}/reference)
  target_compile_definitions(${name} PRIVATE KIWI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${KIWI_TEST_LAUNCHER} $<TARGET_FILE:${name}>)
endforeach()
target_link_libraries(test_live PRIVATE Threads::Threads)
target_link_libraries(test_threads PRIVATE Threads::Threads)
target_link_libraries(test_subspace PRIVATE Threads::Threads)
# the generator's known answers are checked on its private source
target_sources(test_sweep PRIVATE ${PROJECT_SOURCE_DIR}/src/sweep/counter_rng.c)
target_include_directories(test_sweep PRIVATE ${PROJECT_SOURCE_DIR}/src)

if(KIWI_BUILD_CLI)
  # the CLI tests start kiwi through a shell: the launcher as shell words
  list(JOIN KIWI_TEST_LAUNCHER " " CLI_LAUNCHER)
  foreach(name test_cli test_cli_sim test_cli_live test_cli_plot test_cli_numerics
               test_cli_crossval
               test_cli_control test_cli_fit test_cli_sweep test_cli_export
               test_cli_layout_runs test_cli_codegen test_cli_udea test_cli_report)
    add_executable(${name} ${name}.c cli_run.c)
    target_link_libraries(${name} PRIVATE kiwi PkgConfig::CMOCKA kiwi_warnings ${KIWI_LIBM})
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/reference)
    # each program its own scratch folder, so that ctest -j can run them
    file(MAKE_DIRECTORY ${KIWI_TEST_TMP}/${name})
    target_compile_definitions(${name} PRIVATE
      KIWI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      KIWI_CLI="$<TARGET_FILE:kiwi_cli>"
      KIWI_TEST_TMP="${KIWI_TEST_TMP}/${name}"
      CLI_LAUNCHER="${CLI_LAUNCHER}")
    add_dependencies(${name} kiwi_cli)
    add_test(NAME ${name} COMMAND ${KIWI_TEST_LAUNCHER} $<TARGET_FILE:${name}>)
  endforeach()
endif()

if(KIWI_MPI AND KIWI_BUILD_CLI)
  add_test(NAME mpi_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep.sh
    $<TARGET_FILE:kiwi_cli> ${PROJECT_SOURCE_DIR} ${KIWI_TEST_TMP}/mpi_sweep)
endif()

add_subdirectory(fuzz)

# Every public header compiles on its own as C99 with -pedantic -Werror.
file(GLOB KIWI_PUBLIC_HEADERS RELATIVE ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_SOURCE_DIR}/include/*.h ${PROJECT_SOURCE_DIR}/include/kiwi/*.h)
list(APPEND KIWI_PUBLIC_HEADERS kiwi/version.h kiwi/export.h)
set(KIWI_HEADERTEST_SOURCES)
foreach(header ${KIWI_PUBLIC_HEADERS})
  string(MAKE_C_IDENTIFIER ${header} stem)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/headertest/${stem}.c)
  file(WRITE ${source}.in "#include \"${header}\"\n#include \"${header}\"\nint kiwi_headertest_${stem}(void);\nint kiwi_headertest_${stem}(void) { return 0; }\n")
  configure_file(${source}.in ${source} COPYONLY)
  list(APPEND KIWI_HEADERTEST_SOURCES ${source})
endforeach()
add_library(kiwi_headertest OBJECT ${KIWI_HEADERTEST_SOURCES})
target_include_directories(kiwi_headertest PRIVATE
  ${PROJECT_SOURCE_DIR}/include ${KIWI_GENERATED_INCLUDE})
set_target_properties(kiwi_headertest PROPERTIES C_STANDARD 99 C_EXTENSIONS OFF)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kiwi_headertest PRIVATE -Wall -Wextra -pedantic -Werror)
endif()

# The installed package, used by a separate program through CMake and
# through pkg-config, shared and static. (Not in sanitized builds: a plain
# consumer cannot link a sanitized library.)
if(NOT KIWI_SANITIZE)
  add_test(NAME test_consumer
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh
            ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer
            ${KIWI_TEST_TMP}/consumer ${CMAKE_C_COMPILER})
  set_tests_properties(test_consumer PROPERTIES TIMEOUT 300)
endif()

# The stepper test links the static library with malloc, calloc, realloc
# and free wrapped, to count the library's allocations during steps.
add_executable(test_stepper test_stepper.c)
target_compile_definitions(test_stepper PRIVATE KIWI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_stepper PRIVATE kiwi_static PkgConfig::CMOCKA
  PkgConfig::LAPACKE PkgConfig::LAPACK ${KIWI_SLICOT_LINK} kiwi_warnings ${KIWI_LIBM}
  "-Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free")
add_test(NAME test_stepper COMMAND ${KIWI_TEST_LAUNCHER} $<TARGET_FILE:test_stepper>)

# The floor tests check the private floor code (src/sim/floor.c, the
# Kiwi's and a layout's) against their closed forms: they link the static
# library, which holds it.
foreach(name test_floor test_layout_floor)
  add_executable(${name} ${name}.c)
  target_compile_definitions(${name} PRIVATE KIWI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE kiwi_static PkgConfig::CMOCKA
    PkgConfig::LAPACKE PkgConfig::LAPACK ${KIWI_SLICOT_LINK} kiwi_warnings ${KIWI_LIBM})
  add_test(NAME ${name} COMMAND ${KIWI_TEST_LAUNCHER} $<TARGET_FILE:${name}>)
endforeach()

# Only the kiwi_ API leaves the shared library, and all of it does.
add_test(NAME test_exports
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh $<TARGET_FILE:kiwi>
          ${PROJECT_SOURCE_DIR}/include)

# The generated law, the plant and the freestanding core on an emulated
# Cortex-M4F (QEMU's mps2-an386) against the host (tests/firmware/run.sh,
# docs/embedded.md), when Debian's gcc-arm-none-eabi,
# libnewlib-arm-none-eabi and qemu-system-arm are installed (CI installs
# them and checks that the test is there). Its law is an LQI (SLICOT).
find_program(KIWI_ARM_GCC arm-none-eabi-gcc)
find_program(KIWI_QEMU_ARM qemu-system-arm)
if(KIWI_ARM_GCC AND KIWI_QEMU_ARM AND KIWI_SLICOT AND NOT KIWI_SANITIZE
   AND NOT KIWI_TEST_LAUNCHER AND TARGET kiwi_cli)
  add_test(NAME firmware_qemu
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware/run.sh
            $<TARGET_FILE:kiwi_cli> ${PROJECT_SOURCE_DIR}
            ${KIWI_TEST_TMP}/firmware ${CMAKE_C_COMPILER})
  set_tests_properties(firmware_qemu PROPERTIES TIMEOUT 1200
    PASS_REGULAR_EXPRESSION "single: the pose agrees within 1e-5")
endif()
