# bikesim_loop: the cycle (Controller), the command schedule, RT set-up and the RT loop, shared by bikesimd and
# `bikesim simulate`. It takes plain settings (ControllerConfig, RtSetupConfig): no configuration reader, no rig backend.
bikesim_add_library(bikesim_loop
  SOURCES src/controller.cpp src/rt_setup.cpp src/rt_loop.cpp
  DEPS bikesim_core bikesim_hal bikesim_ipc)

# bikesim_loop_from_config: those settings from a config::Config (bikesimd, `bikesim simulate`, tests, benches).
add_subdirectory(from_config)
