# The Rig interface (header only) and its backends: sim/ (the physical rig as a simulation) and can/ (SocketCAN).
add_library(bikesim_hal INTERFACE)
add_library(bikesim::bikesim_hal ALIAS bikesim_hal)
target_include_directories(bikesim_hal INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

foreach(backend sim can)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${backend}/CMakeLists.txt)
    add_subdirectory(${backend})
  endif()
endforeach()
