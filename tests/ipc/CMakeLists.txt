# ipc tests: real shared memory (/dev/shm, unique names), real Unix sockets, real processes (ring_test_peer).
add_executable(ring_test_peer ring_test_peer.cpp)
target_link_libraries(ring_test_peer PRIVATE bikesim_ipc spdlog::spdlog)
target_include_directories(ring_test_peer PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
bikesim_target_defaults(ring_test_peer)

set(_peer_def RING_TEST_PEER="$<TARGET_FILE:ring_test_peer>")

bikesim_add_test(test_ipc_ring_layout SOURCES test_ring_layout.cpp DEPS bikesim_ipc LABELS ipc)
bikesim_add_test(test_ipc_state_ring SOURCES test_state_ring.cpp DEPS bikesim_ipc LABELS ipc)
# Under ThreadSanitizer (tsan preset) without the allocation counter: TSan owns operator new.
set(truncation_deps bikesim_ipc)
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize=thread")
  list(APPEND truncation_deps bikesim_allocation_counter)
endif()
bikesim_add_test(test_ipc_ring_truncation SOURCES test_ring_truncation.cpp DEPS ${truncation_deps} LABELS ipc)
target_compile_definitions(test_ipc_state_ring PRIVATE ${_peer_def})
add_dependencies(test_ipc_state_ring ring_test_peer)
bikesim_add_test(test_ipc_spsc_queue SOURCES test_spsc_queue.cpp DEPS bikesim_ipc LABELS ipc)
bikesim_add_test(test_ipc_ring_stress SOURCES test_ring_stress.cpp DEPS bikesim_ipc LABELS ipc)
target_compile_definitions(test_ipc_ring_stress PRIVATE ${_peer_def})
add_dependencies(test_ipc_ring_stress ring_test_peer)
bikesim_add_test(test_ipc_control SOURCES test_control.cpp test_control_connections.cpp test_control_outcomes.cpp DEPS bikesim_ipc spdlog::spdlog LABELS ipc)
bikesim_add_test(test_ipc_csv SOURCES test_csv_record_writer.cpp DEPS bikesim_ipc LABELS ipc)
bikesim_add_test(test_ipc_command_table SOURCES test_command_table.cpp DEPS bikesim_ipc LABELS ipc)

if(TARGET bikesimctl)
  bikesim_add_test(test_bikesimctl SOURCES test_bikesimctl.cpp DEPS bikesim_ipc LABELS ipc)
  target_compile_definitions(test_bikesimctl PRIVATE ${_peer_def} BIKESIMCTL="$<TARGET_FILE:bikesimctl>")
  add_dependencies(test_bikesimctl ring_test_peer bikesimctl)
endif()

# The connection policy and the log throttle (private headers of ipc/src).
bikesim_add_test(test_ipc_connection_policy SOURCES test_connection_policy.cpp DEPS bikesim_ipc spdlog::spdlog LABELS ipc)
target_include_directories(test_ipc_connection_policy PRIVATE ${PROJECT_SOURCE_DIR}/ipc/src)
