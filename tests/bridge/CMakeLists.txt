# bikesim-bridge (issue 13): unit tests of the protocol pieces; end-to-end runs with the daemon on the virtual rig,
# the bridge, Node clients (@foxglove/ws-protocol, raw sockets) and Debian's chromium through puppeteer-core.
# Everything that opens a socket or a DDS participant runs through tests/support/netns-run (a netns with only lo).
# DDS domain ids 140-149 belong to these tests.
if(NOT TARGET bikesim-bridge)
  return()
endif()
bikesim_add_test(test_bridge_protocol SOURCES test_bridge_protocol.cpp DEPS bikesim_bridge_core LABELS bridge)

add_test(NAME systemd.verify_bridge_unit
         COMMAND systemd-analyze verify ${PROJECT_BINARY_DIR}/systemd/test/bikesim-bridge.service)
set_tests_properties(systemd.verify_bridge_unit PROPERTIES LABELS bridge)

if(NOT TARGET bikesim_viewer)
  message(STATUS "bridge tests with Node and chromium: off (no node/npm)")
  return()
endif()
set(netns ${PROJECT_SOURCE_DIR}/tests/support/netns-run)
set(bin $<TARGET_FILE:bikesimd> $<TARGET_FILE:bikesimctl> $<TARGET_FILE:bikesim-bridge>)
foreach(part protocol browser)
  add_test(NAME bridge_e2e_${part}
           COMMAND ${netns} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_e2e.sh ${part} ${bin} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_BINARY_DIR}/web/dist)
  set_tests_properties(bridge_e2e_${part} PROPERTIES LABELS "bridge;dds" TIMEOUT 600 RUN_SERIAL TRUE)
endforeach()
# Three daemons (rig_id rig-a/b/c) on domain 142, bikesimctl pose --rig, one bridge, the viewer's three bicycles.
add_test(NAME bridge_e2e_rigs
         COMMAND ${netns} ${CMAKE_CURRENT_SOURCE_DIR}/bridge_rigs.sh ${bin} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_BINARY_DIR}/web/dist)
set_tests_properties(bridge_e2e_rigs PROPERTIES LABELS "bridge;dds" TIMEOUT 600 RUN_SERIAL TRUE)
