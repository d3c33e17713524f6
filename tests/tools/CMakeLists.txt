bikesim_add_test(test_bikesim_cli SOURCES test_bikesim_cli.cpp DEPS nlohmann_json::nlohmann_json Eigen3::Eigen bikesim_config bikesim_core)
add_dependencies(test_bikesim_cli bikesim)
