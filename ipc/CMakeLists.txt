# ipc: state ring in shared memory (ABI v1), control socket protocol + server, CSV recording (docs/design.md §7, §8, §10).
# The DDS publisher/subscriber lives in ipc/dds/ (its own CMakeLists.txt, owned separately).
bikesim_add_library(bikesim_ipc
  SOURCES
    src/posix_util.cpp
    src/mapping_guard.cpp
    src/state_ring_writer.cpp
    src/ring_mapping.cpp
    src/state_ring_reader.cpp
    src/ring_status.cpp
    src/ring_owner.cpp
    src/control_protocol.cpp
    src/control_server.cpp
    src/connection_policy.cpp
    src/connection_state.cpp
    src/fd_reserve.cpp
    src/log_throttle.cpp
    src/control_client.cpp
    src/csv_record_writer.cpp
    src/shortest_double.cpp
    src/run_folder.cpp
  DEPS nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_DEPS spdlog::spdlog fmt::fmt bikesim_platform)
if(TARGET bikesim_core)
  target_link_libraries(bikesim_ipc PUBLIC bikesim_core)
else()
  # The core library target may not exist yet; ipc needs only its headers (cycle_record, loop_counters, run_state).
  target_include_directories(bikesim_ipc PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include>)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dds/CMakeLists.txt)
  add_subdirectory(dds)
endif()
