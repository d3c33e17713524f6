# bikesim_can: SocketCAN transport (and, from the CANopen work, the CANopen master, CiA 402 drive, CanRig).
# Add sources to BIKESIM_CAN_SOURCES.
set(BIKESIM_CAN_SOURCES
  src/can_error_decoder.cpp
  src/socketcan_frame.cpp
  src/socketcan_bus.cpp
)
# CANopen master subset, CiA 402 drive, CanRig (canopen engineer).
list(APPEND BIKESIM_CAN_SOURCES
  src/canopen_names.cpp src/clock.cpp src/sdo_abort.cpp src/emcy.cpp src/nmt.cpp src/pdo.cpp
  src/sdo_client.cpp src/sdo_server.cpp src/sdo_blocking.cpp src/cia402.cpp src/can_rig_config.cpp
  src/can_rig.cpp src/can_rig_boot.cpp src/can_rig_describe.cpp)
bikesim_add_library(bikesim_can SOURCES ${BIKESIM_CAN_SOURCES} DEPS bikesim_hal bikesim_sim)


# Test support (LoopbackMedium): hal/can/testing, linked by tests, fuzzers and benchmarks only.
add_subdirectory(testing)
