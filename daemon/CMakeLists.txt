# bikesim_rig_factory: the rig backends built from a Config (make_rig for bikesimd; make_virtual_rig for bikesimd,
# `bikesim simulate` and the tests).
bikesim_add_library(bikesim_rig_factory
  SOURCES src/rig_factory.cpp src/virtual_rig_factory.cpp
  DEPS bikesim_config bikesim_sim bikesim_can spdlog::spdlog)

# bikesimd: the daemon.
add_executable(bikesimd
  src/main.cpp src/daemon.cpp src/rt_thread.cpp src/startup_heartbeat.cpp src/systemd_notify.cpp src/supervisor.cpp
  src/pose_bridge.cpp src/ring_keeper.cpp src/ring_setup.cpp)
target_include_directories(bikesimd PRIVATE src)
target_link_libraries(bikesimd PRIVATE bikesim_platform bikesim_loop_from_config bikesim_rig_factory bikesim_dds spdlog::spdlog CLI11::CLI11 PkgConfig::SYSTEMD Threads::Threads
                                       bikesim_tool_common)
bikesim_target_defaults(bikesimd)
bikesim_program(bikesimd SECTION 8 COMPLETION UNIT ${PROJECT_SOURCE_DIR}/systemd/bikesimd.service.in)
