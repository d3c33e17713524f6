add_executable(bikesim main.cpp model_command.cpp simulate_command.cpp virtual_setup.cpp trial_simulate.cpp sweep_command.cpp
               csv_pipeline.cpp)
target_link_libraries(bikesim PRIVATE bikesim_trial bikesim_platform bikesim_loop_from_config bikesim_rig_factory bikesim_sim bikesim_config bikesim_ipc CLI11::CLI11 fmt::fmt
                                      nlohmann_json::nlohmann_json)
target_link_libraries(bikesim PRIVATE bikesim_tool_common)
bikesim_target_defaults(bikesim)
bikesim_program(bikesim SECTION 1 COMPLETION)
