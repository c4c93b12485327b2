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
