# systemd integration: the unit (paths filled in at configure time) and the sysusers.d entry.
set(BIKESIM_SBIN ${CMAKE_INSTALL_FULL_SBINDIR})
set(BIKESIM_CONFIG_DIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/bikesim)
set(BIKESIM_UNIT_DIR ${CMAKE_INSTALL_PREFIX}/lib/systemd/system)
set(BIKESIM_BIN ${CMAKE_INSTALL_FULL_BINDIR})
configure_file(bikesimd.service.in ${CMAKE_CURRENT_BINARY_DIR}/bikesimd.service @ONLY)
configure_file(bikesim-bridge.service.in ${CMAKE_CURRENT_BINARY_DIR}/bikesim-bridge.service @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bikesimd.service ${CMAKE_CURRENT_BINARY_DIR}/bikesim-bridge.service
        DESTINATION lib/systemd/system)
install(FILES bikesim.sysusers.conf DESTINATION lib/sysusers.d RENAME bikesim.conf)

# A copy whose binary and config point into the build tree, for `systemd-analyze verify` in the tests.
set(BIKESIM_SBIN ${PROJECT_BINARY_DIR}/daemon)
set(BIKESIM_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)
set(BIKESIM_BIN ${PROJECT_BINARY_DIR}/tools/bikesim-bridge)
configure_file(bikesimd.service.in ${CMAKE_CURRENT_BINARY_DIR}/test/bikesimd.service @ONLY)
configure_file(bikesim-bridge.service.in ${CMAKE_CURRENT_BINARY_DIR}/test/bikesim-bridge.service @ONLY)
