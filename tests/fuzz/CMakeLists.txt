# Fuzz harnesses of the parsers that read what users write:
#   params       parameter files (kiwi_params_parse), then the model
#   lti_json     --system JSON (kiwi_lti_parse_json)
#   input_table  kiwi sim --input tables (the CLI's reader, from memory)
#   cli_options  the kiwi program's option parser
#   measurement  measured runs (kiwi_measurement_parse), both layouts
#   sweep        sweep specifications (kiwi_sweep_parse) and a first sample
#   weights      --weights files (kiwi_matrix_load_json): Q, R, N, Qn
#
# Every build replays the saved inputs of corpus/<name>/ (the seeds and
# every crash ever found) through its harness as a test. With
# -DKIWI_FUZZ=ON (Clang) the harnesses are also linked to libFuzzer as
# fuzz_<name>; tests/fuzz/run.sh runs them for a bounded time.
set(KIWI_FUZZ_CLI ${PROJECT_SOURCE_DIR}/src/cli)
set(KIWI_FUZZ_HARNESSES params lti_json input_table cli_options measurement
  sweep weights)

function(kiwi_fuzz_sources target name)
  target_sources(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.c)
  if(name STREQUAL "input_table")
    target_sources(${target} PRIVATE ${KIWI_FUZZ_CLI}/input_table.c
      ${KIWI_FUZZ_CLI}/number.c ${KIWI_FUZZ_CLI}/quote.c
      ${KIWI_FUZZ_CLI}/read_line.c $<TARGET_OBJECTS:kiwi_base>)
    target_include_directories(${target} PRIVATE ${KIWI_FUZZ_CLI}
      ${PROJECT_SOURCE_DIR}/src)
  elseif(name STREQUAL "cli_options")
    target_sources(${target} PRIVATE ${KIWI_FUZZ_CLI}/options.c
      ${KIWI_FUZZ_CLI}/usage.c
      ${KIWI_FUZZ_CLI}/number.c ${KIWI_FUZZ_CLI}/quote.c
      $<TARGET_OBJECTS:kiwi_base>)
    target_include_directories(${target} PRIVATE ${KIWI_FUZZ_CLI}
      ${PROJECT_SOURCE_DIR}/src)
  endif()
  target_link_libraries(${target} PRIVATE kiwi kiwi_warnings ${KIWI_LIBM})
endfunction()

foreach(name ${KIWI_FUZZ_HARNESSES})
  add_executable(test_fuzz_${name} replay.c)
  kiwi_fuzz_sources(test_fuzz_${name} ${name})
  add_test(NAME test_fuzz_${name}
    COMMAND ${KIWI_TEST_LAUNCHER} $<TARGET_FILE:test_fuzz_${name}>
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(KIWI_FUZZ)
    add_executable(fuzz_${name})
    kiwi_fuzz_sources(fuzz_${name} ${name})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
