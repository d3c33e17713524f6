# Cost of one 1 ms cycle of the simulated rig, against named baselines measured in the same run.
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE bikesim_sim bikesim_core benchmark::benchmark)
bikesim_target_defaults(bench_sim)

# Noise of T_delta from the speed estimate: default vs firmware speed handling, fixed speed as the baseline.
add_executable(bench_speed_noise speed_noise.cpp)
target_link_libraries(bench_speed_noise PRIVATE bikesim_loop_from_config bikesim_sim bikesim_config)
bikesim_target_defaults(bench_speed_noise)
