# Tests that need SocketCAN (vcan0) or a PREEMPT_RT kernel run inside a QEMU guest booting Debian's kernel through
# tests/vm/run-in-vm (see tests/vm/README.md). Each registers ONE ctest entry "vcan.<name>" labelled "vcan".
#
#   bikesim_add_vcan_test(<name> SOURCES ... [DEPS ...] [RT] [TIMEOUT <s>] [MEMORY <MB>] [LABELS ...])
#     Builds the doctest executable <name> (doctest main linked, BIKESIM_*_DIR defined, like bikesim_add_test) and runs
#     the whole executable once in the guest (one boot, not one per test case; doctest cases are NOT discovered).
#   bikesim_add_vcan_command(<name> COMMAND <cmd> [args...] [RT] [TIMEOUT <s>] [MEMORY <MB>] [LABELS ...]
#                            [WORKING_DIRECTORY <dir>])
#     Runs an arbitrary command (e.g. a shell script starting the daemon and the emulator) in the guest. Target names
#     in COMMAND are not expanded: use $<TARGET_FILE:tgt> generator expressions.
#
#   RT       boot linux-image-rt-amd64 (PREEMPT_RT) instead of linux-image-amd64
#   TIMEOUT  the guest is killed after this many seconds (default 90); ctest's own TIMEOUT is 30 s more
#   MEMORY   guest memory in MB (default 512)
# In the guest: root, the host root read-only (tmpfs overlay), the build tree read-write, cwd = WORKING_DIRECTORY
# (default: the current binary dir), vcan0 up. Exit status 124 = guest timed out, 125 = harness failure.
include_guard(GLOBAL)

option(BIKESIM_VCAN_TESTS "Register the tests that run in the QEMU guest (label vcan)" ON)
set(BIKESIM_VM_RUNNER "${PROJECT_SOURCE_DIR}/tests/vm/run-in-vm" CACHE FILEPATH "The VM harness (tests/vm/run-in-vm)")
set(BIKESIM_VCAN_DEFAULT_TIMEOUT 90 CACHE STRING "Default guest timeout [s] of bikesim_add_vcan_test/command")

function(_bikesim_vcan_register name rt timeout memory working_directory labels)
  set(flags "")
  if(rt)
    list(APPEND flags --rt)
  endif()
  if(memory)
    list(APPEND flags --memory ${memory})
  endif()
  if(NOT timeout)
    set(timeout ${BIKESIM_VCAN_DEFAULT_TIMEOUT})
  endif()
  if(NOT working_directory)
    set(working_directory "${CMAKE_CURRENT_BINARY_DIR}")
  endif()
  add_test(NAME vcan.${name}
           COMMAND "${BIKESIM_VM_RUNNER}" ${flags} --timeout ${timeout} --rw "${PROJECT_SOURCE_DIR}" --rw "${PROJECT_BINARY_DIR}" -- ${ARGN}
           WORKING_DIRECTORY "${working_directory}")
  math(EXPR ctest_timeout "${timeout} + 30")
  set(all_labels vcan ${labels})
  # PROCESSORS 2: the guest has two vCPUs (ctest -j counts them).
  set_tests_properties(vcan.${name} PROPERTIES LABELS "${all_labels}" TIMEOUT ${ctest_timeout} PROCESSORS 2)
endfunction()

function(bikesim_add_vcan_test name)
  cmake_parse_arguments(ARG "RT" "TIMEOUT;MEMORY" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "bikesim_add_vcan_test(${name}): SOURCES is required")
  endif()
  bikesim_add_test_executable(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS})
  if(BIKESIM_VCAN_TESTS)
    _bikesim_vcan_register(${name} "${ARG_RT}" "${ARG_TIMEOUT}" "${ARG_MEMORY}" "" "${ARG_LABELS}"
                           $<TARGET_FILE:${name}>)
  endif()
endfunction()

function(bikesim_add_vcan_command name)
  cmake_parse_arguments(ARG "RT" "TIMEOUT;MEMORY;WORKING_DIRECTORY" "COMMAND;LABELS" ${ARGN})
  if(NOT ARG_COMMAND)
    message(FATAL_ERROR "bikesim_add_vcan_command(${name}): COMMAND is required")
  endif()
  if(BIKESIM_VCAN_TESTS)
    _bikesim_vcan_register(${name} "${ARG_RT}" "${ARG_TIMEOUT}" "${ARG_MEMORY}" "${ARG_WORKING_DIRECTORY}"
                           "${ARG_LABELS}" ${ARG_COMMAND})
  endif()
endfunction()
