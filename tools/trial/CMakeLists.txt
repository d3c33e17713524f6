# bikesim_trial: what `bikesim simulate --protocol`, `bikesim sweep` and `bikesimctl trial run` share: the run folder's
# metadata (run.json, with the build information of --version), the recorder that turns a cycle stream plus the
# applied commands into the three files, and the control command of a protocol action.
bikesim_add_library(bikesim_trial
  SOURCES src/run_metadata.cpp src/trial_command.cpp src/trial_recorder.cpp
  DEPS bikesim_config bikesim_ipc bikesim_platform nlohmann_json::nlohmann_json fmt::fmt)
