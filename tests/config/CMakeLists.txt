bikesim_add_test(test_config SOURCES test_config.cpp test_profiles.cpp test_protocol.cpp DEPS bikesim_config)
