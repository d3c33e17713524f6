add_executable(bikesim main.cpp model_command.cpp simulate_command.cpp)
target_link_libraries(bikesim PRIVATE bikesim_platform bikesim_loop bikesim_sim bikesim_config bikesim_ipc CLI11::CLI11 fmt::fmt
                                      nlohmann_json::nlohmann_json)
target_link_libraries(bikesim PRIVATE bikesim_tool_common)
bikesim_target_defaults(bikesim)
bikesim_program(bikesim SECTION 1 COMPLETION)
