# platform: process-level glue shared by every executable: the --version text (generated at build time from git,
# see cmake/BikesimVersion.cmake), logging that follows sd-daemon(3) when stderr is the journal, and the bounded
# reading of user input files (input_file.hpp: the config, a torque script, a fault script).
include(${PROJECT_SOURCE_DIR}/cmake/BikesimVersion.cmake)
bikesim_add_library(bikesim_platform
  SOURCES src/version.cpp src/journal.cpp src/log_setup.cpp src/input_file.cpp ${BIKESIM_VERSION_SOURCE}
  DEPS spdlog::spdlog fmt::fmt)
target_include_directories(bikesim_platform PRIVATE src)
add_dependencies(bikesim_platform bikesim_build_info)
