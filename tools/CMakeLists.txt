# User-facing programs: bikesim (offline model + simulation), bikesimctl (talks to a running daemon),
# bikesim-rig (CAN rig emulator), bikesim-bridge (Foxglove WebSocket + the viewer).
# Shared by the tools' main(): tools/common/include (header only).
add_library(bikesim_tool_common INTERFACE)
target_include_directories(bikesim_tool_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common/include)

foreach(tool bikesim bikesimctl bikesim-rig bikesim-bridge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
