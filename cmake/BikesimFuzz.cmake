# libFuzzer targets (tests/fuzz/, docs/testing.md "Fuzzing").
#
#   bikesim_add_fuzz_target(<name> SOURCES ... [DEPS ...])
#     <name>.cpp defines LLVMFuzzerTestOneInput. Seeds live in tests/fuzz/corpus/<name>/, findings (crash files kept
#     as regression inputs) in tests/fuzz/crashes/<name>/.
#     - fuzz build (preset `fuzz`, clang, BIKESIM_FUZZ=ON): the executable fuzz_<name>, linked with -fsanitize=fuzzer;
#       tools/fuzz runs every target listed in ${BIKESIM_FUZZ_TARGETS_FILE}.
#     - every other build: fuzz_<name>_replay (the same source + replay_main.cpp, normal compiler) and the ctest entry
#       fuzz_replay.<name> (label fuzz) that replays the corpus and the crash files.
include_guard(GLOBAL)


set(BIKESIM_FUZZ_DIR "${PROJECT_SOURCE_DIR}/tests/fuzz")
set(BIKESIM_FUZZ_TARGETS_FILE "${PROJECT_BINARY_DIR}/fuzz-targets.txt")
file(WRITE "${BIKESIM_FUZZ_TARGETS_FILE}" "")

function(bikesim_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "bikesim_add_fuzz_target(${name}): SOURCES is required")
  endif()
  if(NOT EXISTS "${BIKESIM_FUZZ_DIR}/corpus/${name}")
    message(FATAL_ERROR "bikesim_add_fuzz_target(${name}): no seed corpus in tests/fuzz/corpus/${name}/")
  endif()
  if(BIKESIM_FUZZ)
    set(exe fuzz_${name})
    add_executable(${exe} ${ARG_SOURCES})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
    file(APPEND "${BIKESIM_FUZZ_TARGETS_FILE}" "${name}\n")
  else()
    set(exe fuzz_${name}_replay)
    add_executable(${exe} ${ARG_SOURCES} ${BIKESIM_FUZZ_DIR}/replay_main.cpp)
    add_test(NAME fuzz_replay.${name}
             COMMAND ${exe} ${BIKESIM_FUZZ_DIR}/corpus/${name} ${BIKESIM_FUZZ_DIR}/crashes/${name})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS fuzz)
  endif()
  target_link_libraries(${exe} PRIVATE ${ARG_DEPS})
  target_include_directories(${exe} PRIVATE ${BIKESIM_FUZZ_DIR} ${PROJECT_SOURCE_DIR}/tests/support)
  bikesim_target_defaults(${exe})
endfunction()
