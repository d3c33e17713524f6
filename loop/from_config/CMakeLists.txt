bikesim_add_library(bikesim_loop_from_config
  SOURCES src/from_config.cpp
  DEPS bikesim_loop bikesim_config)
