# bikesim_can_testing: test support for the CAN layer, linked only by tests, fuzzers and benchmarks (never by
# bikesimd): LoopbackMedium, the in-process CAN bus.
bikesim_add_library(bikesim_can_testing SOURCES src/loopback_bus.cpp DEPS bikesim_can)
