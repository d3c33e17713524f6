add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE bikesim_core benchmark::benchmark)
bikesim_target_defaults(bench_core)
