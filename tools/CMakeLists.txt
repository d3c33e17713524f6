# User-facing programs: bikesim (offline model + simulation), bikesimctl (talks to a running daemon),
# bikesim-rig (CAN rig emulator), bikesim-bridge (Foxglove WebSocket + the viewer).
foreach(tool bikesim bikesimctl bikesim-rig bikesim-bridge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
