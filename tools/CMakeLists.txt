# User-facing programs: bikesim (offline model + simulation), bikesimctl (talks to a running daemon),
# bikesim-rig (CAN rig emulator).
add_subdirectory(trial)
foreach(tool bikesim bikesimctl bikesim-rig)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
