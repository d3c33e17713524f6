bikesim_add_test(test_core
  SOURCES
    test_bicycle_parameters.cpp
    test_canonical_matrices.cpp
    test_discretization.cpp
    test_stability.cpp
    test_kalman_filter.cpp
    test_kinematics.cpp
    test_simulator_step.cpp
    test_haptic_law.cpp
    test_foaw_estimator.cpp
  DEPS bikesim_core bikesim_allocation_counter)
