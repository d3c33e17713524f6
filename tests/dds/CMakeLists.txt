# DDS tests (issue 6). EVERY test here runs through tests/support/netns-run (a fresh network namespace with only
# lo; also exports BIKESIM_DDS_REQUIRE_LOOPBACK=1 so a participant is refused if anything else is visible):
# CMAKE_CROSSCOMPILING_EMULATOR makes ctest and doctest's test discovery launch the executables through it.
# Each test uses a domain id of its own (100-129; the benchmark uses 130-132), since /dev/shm is shared between namespaces.
if(NOT TARGET bikesim_dds)
  return()
endif()
set(CMAKE_CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/tests/support/netns-run)

# The daemon's PosePublisher on a synthetic 1 kHz source: two-process tests and the benchmark need no daemon.
add_executable(bikesim-dds-testpub testpub_main.cpp)
target_link_libraries(bikesim-dds-testpub PRIVATE bikesim_dds bikesim_core CLI11::CLI11 nlohmann_json::nlohmann_json)
bikesim_target_defaults(bikesim-dds-testpub)

bikesim_add_test(test_dds_types SOURCES test_types.cpp DEPS bikesim_dds LABELS dds)
bikesim_add_test(test_dds_stream_stats SOURCES test_stream_stats.cpp DEPS bikesim_dds LABELS dds)
bikesim_add_test(test_dds_guard SOURCES test_guard.cpp DEPS bikesim_dds LABELS dds)
bikesim_add_test(test_dds_profiles SOURCES test_profiles.cpp DEPS bikesim_dds LABELS dds)
bikesim_add_test(test_dds_publisher SOURCES test_publisher.cpp DEPS bikesim_dds bikesim_core LABELS dds)
bikesim_add_test(test_dds_pubsub SOURCES test_pubsub.cpp DEPS bikesim_dds bikesimctl_dds_output bikesim_core LABELS dds)
target_compile_definitions(test_dds_pubsub PRIVATE BIKESIM_DDS_TESTPUB="$<TARGET_FILE:bikesim-dds-testpub>")
add_dependencies(test_dds_pubsub bikesim-dds-testpub)

# bikesimctl pose / dds-status as real processes (bikesimctl is built by tools/bikesimctl when present).
if(TARGET bikesimctl)
  add_test(NAME dds_bikesimctl_commands
           COMMAND ${PROJECT_SOURCE_DIR}/tests/support/netns-run ${CMAKE_CURRENT_SOURCE_DIR}/bikesimctl_dds.sh
                   $<TARGET_FILE:bikesimctl> $<TARGET_FILE:bikesim-dds-testpub> 118)
  set_tests_properties(dds_bikesimctl_commands PROPERTIES LABELS dds TIMEOUT 60)
endif()

# config/dds-lab.xml between two network namespaces joined by one veth pair (domain 128; needs root: ip link).
if(TARGET bikesimctl AND TARGET bikesimd)
  add_test(NAME dds_lab_profile_over_veth
           COMMAND ${PROJECT_SOURCE_DIR}/tests/support/netns-run ${CMAKE_CURRENT_SOURCE_DIR}/lab_veth.sh
                   $<TARGET_FILE:bikesimd> $<TARGET_FILE:bikesimctl> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(dds_lab_profile_over_veth PROPERTIES LABELS "dds;bridge" TIMEOUT 120 RUN_SERIAL TRUE)
endif()
