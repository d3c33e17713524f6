# CAN tests. Host tests: bikesim_add_test. Tests needing SocketCAN run in the QEMU guest (tests/vm/README.md):
# bikesim_add_vcan_test / bikesim_add_vcan_command from cmake/BikesimVcan.cmake (ctest entries vcan.<name>).
include(${PROJECT_SOURCE_DIR}/cmake/BikesimVcan.cmake)

# SocketCAN wrapper (hal/can/src/socketcan_*.cpp, can_error_decoder.cpp)
bikesim_add_test(test_socketcan_host SOURCES test_socketcan_host.cpp DEPS bikesim_can)
bikesim_add_vcan_test(test_socketcan_vcan SOURCES test_socketcan_vcan.cpp DEPS bikesim_can)
