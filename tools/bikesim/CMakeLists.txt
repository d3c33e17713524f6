add_executable(bikesim main.cpp model_command.cpp simulate_command.cpp virtual_setup.cpp trial_simulate.cpp sweep_command.cpp)
target_link_libraries(bikesim PRIVATE bikesim_trial bikesim_loop bikesim_sim bikesim_config bikesim_ipc CLI11::CLI11 fmt::fmt
                                      nlohmann_json::nlohmann_json)
bikesim_target_defaults(bikesim)
install(TARGETS bikesim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
