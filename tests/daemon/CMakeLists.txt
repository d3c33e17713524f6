bikesim_add_test(test_daemon_controller SOURCES test_controller.cpp test_haptic_laws.cpp DEPS bikesim_loop_from_config bikesim_rig_factory)
bikesim_add_test(test_daemon_rt_loop SOURCES test_rt_loop.cpp test_rt_schedule.cpp DEPS bikesim_loop_from_config bikesim_rig_factory bikesim_allocation_counter)
bikesim_add_test(test_daemon_rt_contract SOURCES test_rt_contract.cpp DEPS bikesim_loop_from_config bikesim_rig_factory bikesim_allocation_counter)
bikesim_add_test(test_daemon_process SOURCES test_daemon_process.cpp test_ring_truncation_process.cpp
                 test_ring_ownership_process.cpp test_command_outcomes_process.cpp test_trial_run_process.cpp
                 DEPS Threads::Threads bikesim_ipc)
add_dependencies(test_daemon_process bikesimd bikesimctl)

# The shipped units (paths pointed into the build tree) pass systemd's own checker, which also looks up the man pages
# their Documentation= names (MANPATH: the ones generated in this build).
get_property(unit_test_dir GLOBAL PROPERTY BIKESIM_UNIT_TEST_DIR)
add_test(NAME systemd.verify_unit
         COMMAND ${CMAKE_COMMAND} -E env MANPATH=${PROJECT_BINARY_DIR}/man
                 systemd-analyze verify ${unit_test_dir}/bikesimd.service)

bikesim_add_test(test_daemon_e2e SOURCES test_daemon_e2e.cpp DEPS Threads::Threads)
add_dependencies(test_daemon_e2e bikesimd bikesimctl)

# bikesimd + the CAN rig emulator on vcan0 in the QEMU guest with the PREEMPT_RT kernel (tests/vm).
include(${PROJECT_SOURCE_DIR}/cmake/BikesimVcan.cmake)
bikesim_add_vcan_command(daemon_vcan RT
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon_vcan.sh $<TARGET_FILE:bikesimd> $<TARGET_FILE:bikesimctl>
          $<TARGET_FILE:bikesim> $<TARGET_FILE:bikesim-rig> ${CMAKE_CURRENT_BINARY_DIR}
  TIMEOUT 300)

# bikesimd's DDS pose/status with bikesimctl subscribers, in a network namespace with only lo.
add_test(NAME daemon.dds_pose
         COMMAND ${PROJECT_SOURCE_DIR}/tests/support/netns-run ${CMAKE_CURRENT_SOURCE_DIR}/daemon_dds.sh
                 $<TARGET_FILE:bikesimd> $<TARGET_FILE:bikesimctl> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR} 140)
set_tests_properties(daemon.dds_pose PROPERTIES LABELS "dds" TIMEOUT 180 RUN_SERIAL ON)

# bikesimctl calibrate against bikesimd on the virtual rig (real processes and ring).
bikesim_add_test(test_daemon_calibrate SOURCES test_calibrate.cpp DEPS Threads::Threads bikesim_config)
add_dependencies(test_daemon_calibrate bikesimd bikesimctl)

# The control socket of a real bikesimd under abuse: idle connections, per-user limits, descriptors running out,
# connection floods (issue 10, items 2, 8, 13).
bikesim_add_test(test_daemon_control SOURCES test_control_connections.cpp DEPS Threads::Threads nlohmann_json::nlohmann_json)
add_dependencies(test_daemon_control bikesimd bikesimctl)
