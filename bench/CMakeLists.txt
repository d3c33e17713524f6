# Google Benchmark programs and baseline comparison scripts; figures go into the README.
find_package(benchmark REQUIRED)
foreach(dir core sim ipc dds can loop)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
