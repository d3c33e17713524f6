# Self-tests of the VM harness (tests/vm/README.md). The functions live in cmake/BikesimVcan.cmake.
include(${PROJECT_SOURCE_DIR}/cmake/BikesimVcan.cmake)

if(BIKESIM_VCAN_TESTS)
  # Runs on the host and boots several guests itself (one in the background).
  add_test(NAME vcan.harness
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test-harness.sh ${CMAKE_CURRENT_BINARY_DIR}/harness-scratch)
  set_tests_properties(vcan.harness PROPERTIES LABELS vcan TIMEOUT 180 PROCESSORS 2)
endif()

# PREEMPT_RT guest: /sys/kernel/realtime, mlockall, SCHED_FIFO, chrt.
bikesim_add_vcan_test(test_vm_rt_kernel SOURCES test_vm_rt_kernel.cpp RT)
