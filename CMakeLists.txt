cmake_minimum_required(VERSION 3.25)
project(bikesim VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Model-based haptic bicycle simulator daemon")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CTest)

option(BIKESIM_WERROR "Treat warnings as errors" ON)
option(BIKESIM_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)

# Every target of the project gets the same warning set (see cmake/BikesimWarnings.cmake).
include(cmake/BikesimWarnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(doctest REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# Layers, dependencies pointing down only (docs/design.md §2).
foreach(layer core config hal ipc daemon tools systemd web)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(BIKESIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/bikesim
        FILES_MATCHING PATTERN "*.toml" PATTERN "*.xml")
