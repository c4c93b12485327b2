# Example programs: linked to the library exactly as a consumer links it,
# and run by ctest so that they cannot rot.
add_executable(example_quickstart quickstart.c)
target_link_libraries(example_quickstart PRIVATE kiwi::kiwi)
if(KIWI_BUILD_TESTS)
  add_test(NAME example_quickstart COMMAND example_quickstart)
  set_tests_properties(example_quickstart PROPERTIES PASS_REGULAR_EXPRESSION
    "steady wheel speed: 0\\.013029 rad/s per V.*xi' = 0\\.058890 m/s, eta' = 0\\.000000 m/s, omega = 0\\.000000")
endif()

add_executable(example_readme readme_example.c)
target_link_libraries(example_readme PRIVATE kiwi::kiwi)
if(KIWI_BUILD_TESTS)
  add_test(NAME example_readme COMMAND example_readme
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_readme PROPERTIES PASS_REGULAR_EXPRESSION
    "A\\(4,4\\) = -[0-9.]+ 1/s")
endif()

add_executable(example_square_path square_path.c)
target_link_libraries(example_square_path PRIVATE kiwi::kiwi ${KIWI_LIBM})
if(KIWI_BUILD_TESTS)
  add_test(NAME example_square_path COMMAND example_square_path)
  set_tests_properties(example_square_path PROPERTIES PASS_REGULAR_EXPRESSION
    "t =  4\\.0 s: x =  0\\.01984 m.*t =  8\\.0 s: x =  0\\.02000 m, y =  0\\.01984 m.*back at the start: yes")
endif()

add_executable(example_fleet_tolerances fleet_tolerances.c)
target_link_libraries(example_fleet_tolerances PRIVATE kiwi::kiwi ${KIWI_LIBM})
if(KIWI_BUILD_TESTS)
  add_test(NAME example_fleet_tolerances COMMAND example_fleet_tolerances)
  set_tests_properties(example_fleet_tolerances PROPERTIES PASS_REGULAR_EXPRESSION
    "50 robots, 1500 Jacobian entries, KLU.*v_xi  from 0\\.00[0-9]+ to 0\\.0[0-9]+ m/s.*drift sideways: yes")
endif()

add_executable(example_validation validation.c)
target_link_libraries(example_validation PRIVATE kiwi::kiwi ${KIWI_LIBM})
if(KIWI_BUILD_TESTS)
  add_test(NAME example_validation COMMAND example_validation)
  set_tests_properties(example_validation PROPERTIES
    PASS_REGULAR_EXPRESSION "no effect, ok.*equal, ok.*small, ok.*separated, ok"
    FAIL_REGULAR_EXPRESSION "FAILED")
endif()

add_executable(example_speed_control speed_control.c)
target_link_libraries(example_speed_control PRIVATE kiwi::kiwi ${KIWI_LIBM})
if(KIWI_BUILD_TESTS)
  add_test(NAME example_speed_control COMMAND example_speed_control)
  set_tests_properties(example_speed_control PROPERTIES PASS_REGULAR_EXPRESSION
    "A\\. PI per wheel: +RMS error [0-9.e+-]+ rad/s.*B\\. full-model design: +RMS error [0-9.e+-]+ rad/s.*tracks better: yes")
endif()

add_executable(example_models models.c)
target_link_libraries(example_models PRIVATE kiwi::kiwi)
if(KIWI_BUILD_TESTS)
  add_test(NAME example_models COMMAND example_models
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(example_models PROPERTIES PASS_REGULAR_EXPRESSION
    "params/ethon\\.csv: 9 states, 3 inputs, 12 outputs.*-8458.*params/robotino\\.csv: 9 states")
endif()
