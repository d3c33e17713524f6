# CAN benchmarks (issue 5): per-cycle frames and bus load (computed), master cycle cost, and the SYNC -> TPDO round
# trip on vcan against bikesim-rig (run-sync-roundtrip.sh, inside the QEMU guest).
if(NOT TARGET bikesim_rig_emulator)
  return()
endif()
add_executable(bench_can_frames bench_can_frames.cpp)
target_link_libraries(bench_can_frames PRIVATE bikesim_can bikesim_can_testing bikesim_rig_emulator benchmark::benchmark)
bikesim_target_defaults(bench_can_frames)

add_executable(bikesim-can-sync-roundtrip sync_roundtrip.cpp)
target_link_libraries(bikesim-can-sync-roundtrip PRIVATE bikesim_can bikesim_rig_emulator CLI11::CLI11)
bikesim_target_defaults(bikesim-can-sync-roundtrip)
