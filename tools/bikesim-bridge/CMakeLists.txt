# bikesim-bridge: Foxglove WebSocket protocol v1 + the viewer's files over HTTP (libwebsockets).
pkg_check_modules(LWS REQUIRED IMPORTED_TARGET libwebsockets)

# The protocol and fan-out pieces without sockets, for the unit tests.
add_library(bikesim_bridge_core STATIC foxglove_protocol.cpp channels.cpp hub.cpp client_queue.cpp)
target_include_directories(bikesim_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bikesim_bridge_core PUBLIC bikesim_dds nlohmann_json::nlohmann_json Threads::Threads)
bikesim_target_defaults(bikesim_bridge_core)

add_executable(bikesim-bridge main.cpp bridge_options.cpp ws_server.cpp ws_session.cpp ring_source.cpp dds_source.cpp)
target_link_libraries(bikesim-bridge PRIVATE bikesim_platform bikesim_bridge_core bikesim_ipc bikesim_config CLI11::CLI11
                                             PkgConfig::LWS bikesim_tool_common fmt::fmt)
target_compile_definitions(bikesim-bridge PRIVATE
  BIKESIM_WEB_BUILD_ROOT="${PROJECT_BINARY_DIR}/web/dist"
  BIKESIM_WEB_INSTALLED_ROOT="${CMAKE_INSTALL_FULL_DATADIR}/bikesim/web")
bikesim_target_defaults(bikesim-bridge)
bikesim_program(bikesim-bridge SECTION 1 UNIT ${PROJECT_SOURCE_DIR}/systemd/bikesim-bridge.service.in)
