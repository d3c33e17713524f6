# bikesim_can: what bikesimd links: SocketCAN transport, the CANopen codecs (NMT, SDO, PDO, EMCY, CiA 402 words),
# the master (SDO client, CanRig). Add sources to BIKESIM_CAN_SOURCES. The drive side is drive/, test support testing/.
set(BIKESIM_CAN_SOURCES
  src/can_error_decoder.cpp
  src/socketcan_frame.cpp
  src/socketcan_bus.cpp
  src/socketcan_error.cpp
)
# CANopen codecs and the master: SDO client, CiA 402 master side, CanRig.
list(APPEND BIKESIM_CAN_SOURCES
  src/canopen_names.cpp src/clock.cpp src/sdo_abort.cpp src/emcy.cpp src/nmt.cpp src/pdo.cpp
  src/sdo_client.cpp src/sdo_blocking.cpp src/cia402.cpp src/drive_scaling.cpp
  src/can_rig.cpp src/can_rig_boot.cpp src/can_rig_describe.cpp src/socketcan_rig.cpp)
bikesim_add_library(bikesim_can SOURCES ${BIKESIM_CAN_SOURCES} DEPS bikesim_hal bikesim_core bikesim_rig_config)


# The drive side (object dictionary, SDO server, CiA 402 device): the emulator and tests only.
add_subdirectory(drive)
# Test support (LoopbackMedium): hal/can/testing, linked by tests, fuzzers and benchmarks only.
add_subdirectory(testing)
