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
option(BIKESIM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; preset fuzz, tools/fuzz) instead of the tests" OFF)

# Every target of the project gets the same warning set (see cmake/BikesimWarnings.cmake).
include(cmake/BikesimWarnings.cmake)
# bikesim_program(): the one call that makes an executable part of the product (install, man page, completion, unit).
include(cmake/BikesimPrograms.cmake)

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

# The shipped configs go to ${sysconfdir}/bikesim: /etc/bikesim with CMAKE_INSTALL_PREFIX=/usr (the presets'
# prefix, as Debian builds), ${prefix}/etc/bikesim otherwise; the unit and the programs' defaults use the same folder.
file(GLOB BIKESIM_SHIPPED_CONFIGS ${PROJECT_SOURCE_DIR}/config/*.toml ${PROJECT_SOURCE_DIR}/config/*.xml)
install(FILES ${BIKESIM_SHIPPED_CONFIGS} DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/bikesim)
# The example trial protocols (docs/protocols.md) go with them, to ${sysconfdir}/bikesim/protocols.
file(GLOB BIKESIM_SHIPPED_PROTOCOLS ${PROJECT_SOURCE_DIR}/config/protocols/*.toml)
install(FILES ${BIKESIM_SHIPPED_PROTOCOLS} DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/bikesim/protocols)

# The Python package (python/bikesim) and its command; Debian's python3 finds lib/python3/dist-packages under /usr.
install(DIRECTORY python/bikesim DESTINATION lib/python3/dist-packages PATTERN __pycache__ EXCLUDE)
install(PROGRAMS python/bikesim-plot DESTINATION ${CMAKE_INSTALL_BINDIR})

# Layers, dependencies pointing down only (docs/design.md §2).
foreach(layer platform core config hal ipc loop daemon tools web systemd packaging)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

if(BIKESIM_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(BIKESIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

