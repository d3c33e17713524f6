# hal/sim: the physical rig as a simulation (no I/O except reading input files: a rider torque script, and the config through input_file.hpp) and VirtualRig.
bikesim_add_library(bikesim_sim
  SOURCES
    src/config_names.cpp
    src/config_validation.cpp
    src/drive_velocity_loop.cpp
    src/encoders.cpp
    src/gaussian_noise.cpp
    src/input_file.cpp
    src/physical_rig.cpp
    src/riders.cpp
    src/rollers.cpp
    src/steering_assembly.cpp
    src/torque_script.cpp
    src/torque_sensor.cpp
    src/virtual_rig.cpp
  DEPS bikesim_hal bikesim_core Eigen3::Eigen)
