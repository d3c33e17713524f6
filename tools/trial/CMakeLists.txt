# bikesim_trial: what `bikesim simulate --protocol`, `bikesim sweep` and `bikesimctl trial run` share: the run folder's
# metadata (run.json), the recorder that turns a cycle stream plus the applied commands into the three files, and the
# build's version and commit.
set(_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(bikesim_build_info
  COMMAND ${CMAKE_COMMAND} -DOUT=${_version_cpp} -DSRC=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_info.cmake
  BYPRODUCTS ${_version_cpp}
  COMMENT "bikesim version and commit")
bikesim_add_library(bikesim_trial
  SOURCES src/run_metadata.cpp src/trial_recorder.cpp ${_version_cpp}
  DEPS bikesim_config bikesim_ipc nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(bikesim_trial bikesim_build_info)
