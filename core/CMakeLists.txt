# core: the Whipple model, discretization, Kalman filter, virtual torque, kinematics + pitch and the Algorithm-1 step,
# the FOAW speed estimator and its moving average (both rig backends use them).
# Eigen only, no I/O; fixed-size types, no allocation after construction.
bikesim_add_library(bikesim_core
  SOURCES
    src/bicycle_parameters.cpp
    src/canonical_matrices.cpp
    src/state_space.cpp
    src/discretization.cpp
    src/stability.cpp
    src/kalman_filter.cpp
    src/kinematics.cpp
    src/whipple_integrator.cpp
    src/simulator_step.cpp
    src/trial_protocol.cpp
    src/torque_calibration.cpp
    src/foaw_estimator.cpp
    src/moving_average.cpp
  DEPS Eigen3::Eigen)
