set(BIKESIM_REFERENCE_DIR "${PROJECT_SOURCE_DIR}/tests/reference" CACHE PATH
    "Folder with benchmark.json (sources in its README.md), rig-facts.md and fig3a-rig-log.csv")

include(doctest)
add_library(bikesim_doctest_main STATIC doctest_main.cpp)
target_link_libraries(bikesim_doctest_main PUBLIC doctest::doctest nlohmann_json::nlohmann_json)
target_include_directories(bikesim_doctest_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# Counts heap allocations of the calling thread (tests of "the RT path never allocates").
add_library(bikesim_allocation_counter STATIC support/allocation_counter.cpp)
target_include_directories(bikesim_allocation_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)

# One folder of tests per layer; each owns its CMakeLists.txt.
foreach(dir core config hal sim ipc dds can daemon tools vm package system fuzz bridge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
