bikesim_add_test(test_bikesim_cli SOURCES test_bikesim_cli.cpp DEPS nlohmann_json::nlohmann_json Eigen3::Eigen bikesim_config bikesim_core)
add_dependencies(test_bikesim_cli bikesim)
bikesim_add_test(test_trial_cli SOURCES test_trial_cli.cpp DEPS nlohmann_json::nlohmann_json)
add_dependencies(test_trial_cli bikesim)
bikesim_add_test(test_codes_doc SOURCES test_codes_doc.cpp DEPS bikesim_sim bikesim_ipc)
# Every tool against bad inputs (devices, FIFOs, huge values, /dev/full, exit codes), as real processes.
bikesim_add_test(test_tool_inputs SOURCES test_tool_inputs.cpp)
add_dependencies(test_tool_inputs bikesim bikesimd bikesimctl bikesim-rig bikesim-can-master bikesim-can-decode)
if(TARGET bikesim-bridge)  # only where the tree has the bridge
  add_dependencies(test_tool_inputs bikesim-bridge)
  target_compile_definitions(test_tool_inputs PRIVATE BIKESIM_HAVE_BRIDGE=1)
endif()
