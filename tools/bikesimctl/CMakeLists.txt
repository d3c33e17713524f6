# bikesimctl: watch and control a running bikesimd. One file per command group; command_line.cpp registers
# the options of all (the only file with CLI11).
add_executable(bikesimctl
  main.cpp
  command_line.cpp
  status_commands.cpp
  record_command.cpp
  trial_command.cpp
  control_commands.cpp
  calibrate_command.cpp
  dds_commands.cpp)
target_link_libraries(bikesimctl PRIVATE bikesim_platform bikesim_ipc bikesim_config bikesim_hal bikesim_trial CLI11::CLI11 fmt::fmt)
# The output of `pose` and `dds-status`, a library of its own so that tests/dds can run it in-process.
add_library(bikesimctl_dds_output STATIC dds_output.cpp)
target_include_directories(bikesimctl_dds_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bikesimctl_dds_output PUBLIC bikesim_dds PRIVATE nlohmann_json::nlohmann_json)
bikesim_target_defaults(bikesimctl_dds_output)
target_link_libraries(bikesimctl PRIVATE bikesimctl_dds_output)
target_link_libraries(bikesimctl PRIVATE bikesim_tool_common)
bikesim_target_defaults(bikesimctl)
bikesim_program(bikesimctl SECTION 1 COMPLETION)
