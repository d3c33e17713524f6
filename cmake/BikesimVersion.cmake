# The build information behind every executable's --version (platform/include/bikesim/platform/version.hpp).
# The git part is re-read on every build (cmake/write_build_info.cmake rewrites the file only when it changed),
# so a binary built from a tree with uncommitted changes says "dirty".
find_package(fastrtps QUIET)
set(_fastdds_version "${fastrtps_VERSION}")
if(NOT _fastdds_version)
  set(_fastdds_version "not found")
endif()
set(BIKESIM_VERSION_SOURCE ${PROJECT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(bikesim_build_info
  BYPRODUCTS ${BIKESIM_VERSION_SOURCE}
  COMMAND ${CMAKE_COMMAND}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${BIKESIM_VERSION_SOURCE}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -DFASTDDS_VERSION=${_fastdds_version} -DEIGEN_VERSION=${Eigen3_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_build_info.cmake
  COMMENT "build info (git commit, dirty flag) for --version"
  VERBATIM)
