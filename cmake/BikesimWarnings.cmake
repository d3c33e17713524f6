# bikesim_target_defaults(<target>): warnings (as errors) shared by all project targets.
function(bikesim_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  # GCC 12 reports -Wrestrict inside libstdc++'s std::string at -O2 (GCC bug 105329, a false positive).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  # _FORTIFY_SOURCE=2 (Debian's hardening) needs optimization; sanitizers bring their own checks.
  if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug" AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    target_compile_definitions(${target} PRIVATE _FORTIFY_SOURCE=2)
  endif()
  if(BIKESIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# bikesim_add_library(<name> <layer-dir> SOURCES ... DEPS ...): one static library per layer.
function(bikesim_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(bikesim::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  bikesim_target_defaults(${name})
  # The layers are internal static libraries: linked into the executables, never installed (no headers, no .a).
endfunction()

# bikesim_add_test_executable(<name> SOURCES ... DEPS ...): a doctest executable (doctest main linked, BIKESIM_*_DIR
# defined), not registered; bikesim_add_test and bikesim_add_vcan_test (BikesimVcan.cmake) register it.
function(bikesim_add_test_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE bikesim_doctest_main ${ARG_DEPS})
  bikesim_target_defaults(${name})
  target_compile_definitions(${name} PRIVATE
    BIKESIM_REFERENCE_DIR="${BIKESIM_REFERENCE_DIR}"
    BIKESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BIKESIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
endfunction()

# bikesim_add_test(<name> SOURCES ... DEPS ... [LABELS ...]): a doctest executable registered case by case.
function(bikesim_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  bikesim_add_test_executable(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS})
  # 77: every test case of the run called skip_test() (tests/support/skip.hpp), e.g. one that needs root.
  if(ARG_LABELS)
    doctest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" SKIP_RETURN_CODE 77)
  else()
    doctest_discover_tests(${name} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endfunction()
