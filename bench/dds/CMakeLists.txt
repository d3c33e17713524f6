# DDS benchmarks (issue 6): pose end-to-end latency p50/p99/max, loss and publisher write() cost of bikesim's
# Fast DDS stack with the shipped local profiles, against Eclipse Cyclone DDS (Debian cyclonedds-dev 0.10.2)
# publishing the same IDL with the same QoS, in the same network namespace and run.
# Run: bench/dds/run-dds-bench [--seconds S]   (CI short mode: 10 s each; the README figures: --seconds 60)
if(NOT TARGET bikesim_dds OR NOT TARGET bikesim-dds-testpub)
  return()
endif()

add_executable(bikesim-dds-bench-fastdds fastdds_bench.cpp)
target_link_libraries(bikesim-dds-bench-fastdds PRIVATE bikesim_dds CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(bikesim-dds-bench-fastdds PRIVATE BIKESIM_DDS_TESTPUB="$<TARGET_FILE:bikesim-dds-testpub>")
add_dependencies(bikesim-dds-bench-fastdds bikesim-dds-testpub)
bikesim_target_defaults(bikesim-dds-bench-fastdds)

find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  # C types from the same IDL by Cyclone's idlc, at build time into the build tree.
  set(cyclone_gen_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
  find_program(BIKESIM_IDLC idlc REQUIRED)
  add_custom_command(
    OUTPUT ${cyclone_gen_dir}/bikesim_types.c ${cyclone_gen_dir}/bikesim_types.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_gen_dir}
    COMMAND ${BIKESIM_IDLC} -l c -o ${cyclone_gen_dir} ${BIKESIM_DDS_IDL}
    DEPENDS ${BIKESIM_DDS_IDL}
    COMMENT "Cyclone idlc: C types from bikesim_types.idl"
    VERBATIM)
  add_library(bikesim_cyclone_types STATIC ${cyclone_gen_dir}/bikesim_types.c)
  target_include_directories(bikesim_cyclone_types SYSTEM PUBLIC ${cyclone_gen_dir})
  target_link_libraries(bikesim_cyclone_types PUBLIC CycloneDDS::ddsc)

  add_executable(bikesim-dds-bench-cyclone cyclone_bench.cpp)
  target_include_directories(bikesim-dds-bench-cyclone PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds)
  target_link_libraries(bikesim-dds-bench-cyclone PRIVATE bikesim_cyclone_types bikesim_dds bikesim_core
                        CLI11::CLI11 nlohmann_json::nlohmann_json)
  bikesim_target_defaults(bikesim-dds-bench-cyclone)
else()
  message(STATUS "bench/dds: Cyclone DDS not found, the baseline benchmark is not built")
endif()
