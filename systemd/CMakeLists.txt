# systemd integration: the units of bikesim_program(... UNIT ...) (paths filled in at configure time from
# GNUInstallDirs, so CMAKE_INSTALL_PREFIX and CMAKE_INSTALL_SYSCONFDIR reach the unit), the sysusers.d entry (user and
# group bikesim) and the tmpfiles.d entry for the runtime directory /run/bikesim.
#   @BIKESIM_SBIN@ @BIKESIM_BIN@   where the programs are
#   @BIKESIM_CONFIG_DIR@           ${sysconfdir}/bikesim (/etc/bikesim with CMAKE_INSTALL_PREFIX=/usr)
#   @BIKESIM_DOC_DIR@              ${docdir} (README.md is installed there)
set(BIKESIM_UNIT_DIR ${CMAKE_INSTALL_PREFIX}/lib/systemd/system)
set(BIKESIM_CONFIG_DIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/bikesim)
set(BIKESIM_DOC_DIR ${CMAKE_INSTALL_FULL_DOCDIR})
get_property(units GLOBAL PROPERTY BIKESIM_UNITS)
foreach(unit_in IN LISTS units)
  get_filename_component(unit ${unit_in} NAME_WLE)
  set(BIKESIM_SBIN ${CMAKE_INSTALL_FULL_SBINDIR})
  set(BIKESIM_BIN ${CMAKE_INSTALL_FULL_BINDIR})
  configure_file(${unit_in} ${CMAKE_CURRENT_BINARY_DIR}/${unit} @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${unit} DESTINATION lib/systemd/system)
  # A copy whose programs and configs point into the build tree, for `systemd-analyze verify` in the tests.
  set(BIKESIM_SBIN ${PROJECT_BINARY_DIR}/programs)
  set(BIKESIM_BIN ${PROJECT_BINARY_DIR}/programs)
  set(BIKESIM_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)
  configure_file(${unit_in} ${CMAKE_CURRENT_BINARY_DIR}/test/${unit} @ONLY)
  set(BIKESIM_CONFIG_DIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/bikesim)
endforeach()
set_property(GLOBAL PROPERTY BIKESIM_UNIT_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/test)
install(FILES bikesim.sysusers.conf DESTINATION lib/sysusers.d RENAME bikesim.conf)
install(FILES bikesim.tmpfiles.conf DESTINATION lib/tmpfiles.d RENAME bikesim.conf)
