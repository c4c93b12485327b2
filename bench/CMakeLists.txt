# Benchmarks: run by hand (see README), never timed in the test suite.
add_executable(bench_model bench_model.c)
target_link_libraries(bench_model PRIVATE kiwi::kiwi kiwi_warnings)
add_executable(bench_analysis bench_analysis.c)
target_link_libraries(bench_analysis PRIVATE kiwi::kiwi kiwi_warnings)
add_executable(bench_sampling bench_sampling.c)
target_link_libraries(bench_sampling PRIVATE kiwi::kiwi kiwi_warnings)
add_executable(bench_fleet bench_fleet.c)
target_link_libraries(bench_fleet PRIVATE kiwi::kiwi kiwi_warnings ${KIWI_LIBM})
