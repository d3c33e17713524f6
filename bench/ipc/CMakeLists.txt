# State ring benchmarks: publish cost with 0 and 4 reader processes, reader throughput, against a
# pthread_mutex (PTHREAD_PROCESS_SHARED) ring in shared memory with the same payload, measured in the same run.
add_executable(bench_ipc_state_ring bench_state_ring.cpp)
target_link_libraries(bench_ipc_state_ring PRIVATE bikesim_ipc benchmark::benchmark Threads::Threads)
bikesim_target_defaults(bench_ipc_state_ring)
