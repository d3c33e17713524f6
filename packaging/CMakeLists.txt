# The Debian package (CPack DEB): `cmake --build --preset release --target package` gives
# build/release/bikesim_<version>_amd64.deb. Why CPack and not debian/: README "Install on a rig".
# Processed last (CMakeLists.txt), so that every bikesim_program() and unit is known here.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# One date for the man pages (honours SOURCE_DATE_EPOCH for reproducible builds).
string(TIMESTAMP BIKESIM_DOC_DATE "%Y-%m-%d" UTC)

# --- man pages and bash completions, generated from the programs' --help at build time -------------------------
get_property(programs GLOBAL PROPERTY BIKESIM_PROGRAMS)
set(see_also "bikesim.toml(5)")
foreach(p IN LISTS programs)
  get_property(section GLOBAL PROPERTY BIKESIM_PROGRAM_${p}_SECTION)
  list(APPEND see_also "${p}(${section})")
endforeach()
set(man_dir ${PROJECT_BINARY_DIR}/man)
set(completion_dir ${PROJECT_BINARY_DIR}/bash-completion)
set(generated)
foreach(p IN LISTS programs)
  get_property(section GLOBAL PROPERTY BIKESIM_PROGRAM_${p}_SECTION)
  get_property(completion GLOBAL PROPERTY BIKESIM_PROGRAM_${p}_COMPLETION)
  set(page ${man_dir}/man${section}/${p}.${section})
  add_custom_command(OUTPUT ${page} ${page}.gz
    COMMAND ${CMAKE_COMMAND} -E make_directory ${man_dir}/man${section}
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_manpage.py $<TARGET_FILE:${p}> ${p} ${section}
            ${page} --date ${BIKESIM_DOC_DATE} --see-also ${see_also}
    COMMAND gzip -9nkf ${page}
    DEPENDS ${p} gen_manpage.py cli_help.py roff.py
    COMMENT "man page ${p}(${section}) from ${p} --help"
    VERBATIM)
  install(FILES ${page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man${section})
  list(APPEND generated ${page})
  if(completion)
    set(script ${completion_dir}/${p})
    add_custom_command(OUTPUT ${script}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${completion_dir}
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_completion.py $<TARGET_FILE:${p}> ${p} ${script}
      DEPENDS ${p} gen_completion.py cli_help.py
      COMMENT "bash completion of ${p} from ${p} --help"
      VERBATIM)
    install(FILES ${script} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
    list(APPEND generated ${script})
  endif()
endforeach()
set(config_page ${man_dir}/man5/bikesim.toml.5)
add_custom_command(OUTPUT ${config_page} ${config_page}.gz
  COMMAND ${CMAKE_COMMAND} -E make_directory ${man_dir}/man5
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_config_manpage.py
          ${PROJECT_SOURCE_DIR}/docs/configuration.md ${PROJECT_VERSION} ${config_page}
          --date ${BIKESIM_DOC_DATE} --see-also ${see_also}
  COMMAND gzip -9nkf ${config_page}
  DEPENDS ${PROJECT_SOURCE_DIR}/docs/configuration.md gen_config_manpage.py roff.py
  COMMENT "man page bikesim.toml(5) from docs/configuration.md"
  VERBATIM)
install(FILES ${config_page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man5)
list(APPEND generated ${config_page})
add_custom_target(manpages ALL DEPENDS ${generated})
add_dependencies(programs manpages)

# --- documentation: /usr/share/doc/bikesim ------------------------------------------------------------------------
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")
install(FILES ${PROJECT_SOURCE_DIR}/tools/bikesimctl/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        RENAME README.bikesimctl.md)
install(FILES ${PROJECT_SOURCE_DIR}/tools/bikesim-rig/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
        RENAME README.bikesim-rig.md)
install(FILES debian/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES examples/80-can0.network DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
# changelog: Debian format, compressed as policy 12.7 wants (gzip -9n: no name or time stamp, reproducible).
set(changelog_gz ${PROJECT_BINARY_DIR}/packaging/changelog.gz)
add_custom_command(OUTPUT ${changelog_gz}
  COMMAND sh -c "gzip -9nc '${CMAKE_CURRENT_SOURCE_DIR}/debian/changelog' > '${changelog_gz}'"
  DEPENDS debian/changelog VERBATIM)
add_custom_target(package_changelog ALL DEPENDS ${changelog_gz})
add_dependencies(programs package_changelog)
install(FILES ${changelog_gz} DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The changelog's latest entry names the version being built: a mismatch fails at configure time.
file(STRINGS debian/changelog changelog_head LIMIT_COUNT 1)
if(NOT changelog_head MATCHES "^bikesim \\(${PROJECT_VERSION}\\) ")
  message(FATAL_ERROR "packaging/debian/changelog starts with '${changelog_head}', but the project version is "
                      "${PROJECT_VERSION}: add a changelog entry for ${PROJECT_VERSION}")
endif()

include(BikesimDeb.cmake)
