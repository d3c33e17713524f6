bikesim_add_test(test_bikesim_cli SOURCES test_bikesim_cli.cpp DEPS nlohmann_json::nlohmann_json Eigen3::Eigen bikesim_config bikesim_core)
add_dependencies(test_bikesim_cli bikesim)
# Every tool against bad inputs (devices, FIFOs, huge values, /dev/full, exit codes), as real processes.
bikesim_add_test(test_tool_inputs SOURCES test_tool_inputs.cpp)
add_dependencies(test_tool_inputs bikesim bikesimd bikesimctl bikesim-rig bikesim-can-master)
