# hal/sim: the physical rig as a simulation (no I/O except reading a rider torque script through
# bikesim/platform/input_file.hpp) and VirtualRig; it takes the plain structs of bikesim_rig_config.
bikesim_add_library(bikesim_sim
  SOURCES
    src/config_names.cpp
    src/drive_velocity_loop.cpp
    src/encoders.cpp
    src/gaussian_noise.cpp
    src/physical_rig.cpp
    src/riders.cpp
    src/rollers.cpp
    src/steering_assembly.cpp
    src/torque_script.cpp
    src/torque_sensor.cpp
    src/virtual_rig.cpp
  DEPS bikesim_hal bikesim_core bikesim_rig_config bikesim_platform Eigen3::Eigen)
