# Label `system`: systemd as PID 1 with the Debian package installed (tests/system/run-nspawn, README "Install on a
# rig"). The package comes from this build tree (fixture package.build in tests/package). Not in sanitizer builds:
# their programs need the sanitizer runtimes, which the container's archive does not hold.
# On by default (CI runs it: tools/bootstrap prepares the rootfs); it skips (exit 125) when not root or without the
# cached rootfs. `-DBIKESIM_SYSTEM_TESTS=OFF` leaves it out.
option(BIKESIM_SYSTEM_TESTS "Register the systemd-nspawn system test (label system; root, tests/system/prepare)" ON)
if(NOT BIKESIM_SYSTEM_TESTS OR CMAKE_CXX_FLAGS MATCHES "sanitize")
  return()
endif()
add_test(NAME system.nspawn_package
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-nspawn --timeout 300 ${BIKESIM_DEB_FILE}
                 ${CMAKE_CURRENT_SOURCE_DIR}/guest-test.sh ${PROJECT_SOURCE_DIR}/tests/support/checks.sh)
# RUN_SERIAL: the container's RT thread and the watchdog need the two cores to themselves.
set_tests_properties(system.nspawn_package PROPERTIES LABELS system TIMEOUT 360 RUN_SERIAL ON
                     FIXTURES_REQUIRED bikesim_deb SKIP_RETURN_CODE 125)
