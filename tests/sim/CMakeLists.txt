# hal/sim: components, VirtualRig, riders, torque-script loader, closed loop through core::SimulatorStep.
add_library(bikesim_sim_test_support STATIC closed_loop.cpp)
target_link_libraries(bikesim_sim_test_support PUBLIC bikesim_sim bikesim_core)
bikesim_target_defaults(bikesim_sim_test_support)

bikesim_add_test(test_sim_components
  SOURCES test_components.cpp test_gaussian_noise.cpp test_torque_script.cpp test_virtual_rig.cpp
  DEPS bikesim_sim
  LABELS sim)
bikesim_add_test(test_sim_closed_loop
  SOURCES test_closed_loop.cpp
  DEPS bikesim_sim_test_support
  LABELS sim)
bikesim_add_test(test_sim_no_alloc
  SOURCES test_no_alloc.cpp
  DEPS bikesim_sim_test_support bikesim_allocation_counter
  LABELS sim)
