bikesim_add_test(test_config SOURCES test_config.cpp test_profiles.cpp DEPS bikesim_config)
