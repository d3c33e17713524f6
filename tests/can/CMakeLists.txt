# CAN tests. Host tests: bikesim_add_test. Tests needing SocketCAN run in the QEMU guest (tests/vm/README.md):
# bikesim_add_vcan_test / bikesim_add_vcan_command from cmake/BikesimVcan.cmake (ctest entries vcan.<name>).
include(${PROJECT_SOURCE_DIR}/cmake/BikesimVcan.cmake)

# SocketCAN wrapper (hal/can/src/socketcan_*.cpp, can_error_decoder.cpp)
bikesim_add_test(test_socketcan_host SOURCES test_socketcan_host.cpp DEPS bikesim_can)
bikesim_add_test(test_socketcan_error SOURCES test_socketcan_error.cpp DEPS bikesim_can)
bikesim_add_vcan_test(test_socketcan_vcan SOURCES test_socketcan_vcan.cpp DEPS bikesim_can_testing bikesim_can)

# CANopen master subset, CiA 402, CanRig and the rig emulator (canopen engineer).
bikesim_add_test(test_canopen_protocol SOURCES test_canopen_protocol.cpp DEPS bikesim_can_testing bikesim_can)
bikesim_add_test(test_drive_scaling SOURCES test_drive_scaling.cpp DEPS bikesim_can)
bikesim_add_test(test_canopen_sdo SOURCES test_canopen_sdo.cpp DEPS bikesim_can_testing bikesim_can_drive)
bikesim_add_test(test_cia402_state_machine SOURCES test_cia402_state_machine.cpp DEPS bikesim_can_drive)
bikesim_add_test(test_can_rig_inprocess SOURCES test_can_rig_inprocess.cpp
                 DEPS bikesim_can_testing bikesim_can bikesim_rig_emulator bikesim_allocation_counter)
bikesim_add_test(test_can_rig_torque_mode SOURCES test_can_rig_torque_mode.cpp
                 DEPS bikesim_can_testing bikesim_can bikesim_rig_emulator bikesim_allocation_counter)
bikesim_add_test(test_rig_emulator_faults SOURCES test_rig_emulator_faults.cpp DEPS bikesim_can_testing bikesim_rig_emulator)
bikesim_add_test(test_canopen_candump SOURCES test_canopen_candump.cpp DEPS bikesim_can_testing bikesim_rig_emulator)
bikesim_add_test(test_canopen_config SOURCES test_canopen_config.cpp DEPS bikesim_rig_emulator)
bikesim_add_vcan_command(can_rig_vcan
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can_rig_vcan.sh $<TARGET_FILE:bikesim-rig> $<TARGET_FILE:bikesim-can-master>
          $<TARGET_FILE:bikesim-can-decode> ${CMAKE_CURRENT_BINARY_DIR}
  TIMEOUT 400)
bikesim_add_test(test_can_rig_closed_loop SOURCES test_can_rig_closed_loop.cpp DEPS bikesim_can_testing bikesim_rig_emulator bikesim_core)
bikesim_add_vcan_test(test_canopen_sdo_vcan SOURCES test_canopen_sdo_vcan.cpp DEPS bikesim_can TIMEOUT 120)
target_compile_definitions(test_canopen_sdo_vcan PRIVATE BIKESIM_RIG_EXE="$<TARGET_FILE:bikesim-rig>")
add_dependencies(test_canopen_sdo_vcan bikesim-rig)
bikesim_add_test(test_can_rig_rt_contract SOURCES test_can_rig_rt_contract.cpp
                 DEPS bikesim_can_testing bikesim_loop_from_config bikesim_can bikesim_rig_emulator bikesim_allocation_counter)
