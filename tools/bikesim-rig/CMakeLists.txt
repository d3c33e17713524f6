# tools/bikesim-rig: the CAN rig emulator (drive + sensor node in front of hal/sim's PhysicalRig) and a small test
# master (bikesim-can-master) that runs CanRig in a plain loop.
bikesim_add_library(bikesim_rig_emulator
  SOURCES src/emulated_node.cpp src/rig_emulator.cpp src/fault_script.cpp src/can_config_file.cpp src/candump_log.cpp
  DEPS bikesim_can bikesim_can_drive bikesim_sim PRIVATE_DEPS bikesim_config)

add_executable(bikesim-rig src/main.cpp)
target_link_libraries(bikesim-rig PRIVATE bikesim_platform bikesim_rig_emulator bikesim_can bikesim_tool_common CLI11::CLI11 fmt::fmt)
bikesim_target_defaults(bikesim-rig)

add_executable(bikesim-can-master src/master_main.cpp)
target_link_libraries(bikesim-can-master PRIVATE bikesim_platform bikesim_rig_emulator bikesim_can bikesim_core bikesim_tool_common
                                                 CLI11::CLI11 fmt::fmt)
bikesim_target_defaults(bikesim-can-master)

add_executable(bikesim-can-decode src/decode_main.cpp)
target_link_libraries(bikesim-can-decode PRIVATE bikesim_platform bikesim_rig_emulator bikesim_tool_common CLI11::CLI11)
bikesim_target_defaults(bikesim-can-decode)

bikesim_program(bikesim-rig SECTION 1 COMPLETION)
bikesim_program(bikesim-can-master SECTION 1)
bikesim_program(bikesim-can-decode SECTION 1)
