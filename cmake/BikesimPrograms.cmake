# bikesim_program(<target> SECTION <1|8> [COMPLETION] [UNIT <file.service.in>])
#
# The one place that makes an executable part of the product. It
#   - installs it (section 8: sbin, else bin) into the Debian package and `cmake --install`;
#   - adds it to the `programs` target, which is all that tools/run-main builds;
#   - has packaging/CMakeLists.txt generate its man page <target>(<SECTION>) from its --help at build time, and
#     with COMPLETION its bash completion;
#   - with UNIT, configures that systemd unit (the @VARIABLES@ of systemd/CMakeLists.txt), installs it and has
#     `systemd-analyze verify` check it.
# A new executable (e.g. bikesim-bridge) needs only this call in its own CMakeLists.txt.
if(NOT TARGET programs)
  add_custom_target(programs)
endif()

function(bikesim_program target)
  cmake_parse_arguments(ARG "COMPLETION" "SECTION;UNIT" "" ${ARGN})
  if(NOT ARG_SECTION MATCHES "^[18]$")
    message(FATAL_ERROR "bikesim_program(${target}): SECTION must be 1 (user command) or 8 (daemon)")
  endif()
  if(ARG_SECTION STREQUAL "8")
    set(dir ${CMAKE_INSTALL_SBINDIR})
  else()
    set(dir ${CMAKE_INSTALL_BINDIR})
  endif()
  install(TARGETS ${target} RUNTIME DESTINATION ${dir})
  # Debian's hardening (dpkg-buildflags): full RELRO and immediate binding; _FORTIFY_SOURCE in bikesim_target_defaults.
  target_link_options(${target} PRIVATE -Wl,-z,relro,-z,now)
  add_dependencies(programs ${target})
  # build/<preset>/programs/<name>: every program in one folder (the test copies of the units point there).
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/programs
    COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:${target}> ${PROJECT_BINARY_DIR}/programs/${target}
    VERBATIM)
  set_property(GLOBAL APPEND PROPERTY BIKESIM_PROGRAMS ${target})
  set_property(GLOBAL PROPERTY BIKESIM_PROGRAM_${target}_SECTION ${ARG_SECTION})
  set_property(GLOBAL PROPERTY BIKESIM_PROGRAM_${target}_COMPLETION ${ARG_COMPLETION})
  if(ARG_UNIT)
    get_filename_component(unit_in ${ARG_UNIT} ABSOLUTE)
    set_property(GLOBAL APPEND PROPERTY BIKESIM_UNITS ${unit_in})
  endif()
endfunction()
