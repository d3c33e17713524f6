# libFuzzer targets and their replay tests (cmake/BikesimFuzz.cmake; docs/testing.md "Fuzzing").
# Adding a target: one bikesim_add_fuzz_target() line here, its source, and seeds in corpus/<name>/.
include(${PROJECT_SOURCE_DIR}/cmake/BikesimFuzz.cmake)

bikesim_add_fuzz_target(config SOURCES fuzz_config.cpp DEPS bikesim_config)
bikesim_add_fuzz_target(torque_script SOURCES fuzz_torque_script.cpp DEPS bikesim_sim)
bikesim_add_fuzz_target(can_master SOURCES fuzz_can_master.cpp DEPS bikesim_can bikesim_can_testing bikesim_rig_emulator)
bikesim_add_fuzz_target(control_line SOURCES fuzz_control_line.cpp DEPS bikesim_ipc)
bikesim_add_fuzz_target(ring_attach SOURCES fuzz_ring_attach.cpp DEPS bikesim_ipc)
