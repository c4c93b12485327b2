# Example programs: linked to the library exactly as a consumer links it,
# and run by ctest, which checks what they print, so that they cannot rot.
# Every example runs from the repository root (the parameter files are in
# params/).
function(kiwi_example name source expected)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE kiwi::kiwi ${KIWI_LIBM})
  if(KIWI_BUILD_TESTS)
    add_test(NAME ${name} COMMAND ${KIWI_TEST_LAUNCHER} $<TARGET_FILE:${name}>
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "${expected}"
      FAIL_REGULAR_EXPRESSION "FAILED")
  endif()
endfunction()

kiwi_example(example_quickstart quickstart.c
  "steady wheel speed: 0\\.013029 rad/s per V.*xi' = 0\\.058890 m/s, eta' = 0\\.000000 m/s, omega = 0\\.000000")
kiwi_example(example_readme readme_example.c
  "A\\(4,4\\) = -[0-9.]+ 1/s")
kiwi_example(example_square_path square_path.c
  "t =  4\\.0 s: x =  0\\.01984 m.*t =  8\\.0 s: x =  0\\.02000 m, y =  0\\.01984 m.*back at the start: yes")
kiwi_example(example_fleet_tolerances fleet_tolerances.c
  "50 robots, 1500 Jacobian entries, KLU.*v_xi  from 0\\.00[0-9]+ to 0\\.0[0-9]+ m/s.*drift sideways: yes")
kiwi_example(example_validation validation.c
  "no effect, ok.*equal, ok.*wheel 2 peaks at [5-9]\\.[0-9] % of wheel 1.*small, ok.*separated, ok")
kiwi_example(example_speed_control speed_control.c
  "A\\. PI per wheel: +RMS error [0-9.e+-]+ rad/s.*B\\. full-model design: +RMS error [0-9.e+-]+ rad/s.*tracks better: yes")
kiwi_example(example_models models.c
  "params/ethon\\.csv: 9 states, 3 inputs, 12 outputs.*-8458.*params/robotino\\.csv: 9 states")
kiwi_example(example_body_tracking body_tracking.c
  "PI +RMS error [0-9.]+ m/s.*LQI +RMS error [0-9.]+ m/s.*LQG +RMS error [0-9.]+ m/s.*track better than the PI: yes")

# These two design LQR and LQG laws (SLICOT): a build without it
# (-DKIWI_SLICOT=OFF) builds them but does not run them.
if(KIWI_BUILD_TESTS AND NOT KIWI_SLICOT)
  set_tests_properties(example_square_path example_body_tracking
    PROPERTIES DISABLED TRUE)
endif()
