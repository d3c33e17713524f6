# Cost of one 1 ms cycle of the simulated rig, against named baselines measured in the same run.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE bikesim_sim bikesim_core benchmark::benchmark)
bikesim_target_defaults(bench_sim)
