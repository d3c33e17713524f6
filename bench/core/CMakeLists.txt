add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE bikesim_core benchmark::benchmark)
bikesim_target_defaults(bench_core)
# fig3_initial_state.hpp: the paper's Fig. 3 x0, shared with the core tests.
target_include_directories(bench_core PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
