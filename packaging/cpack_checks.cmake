# Read by cpack (CPACK_PROJECT_CONFIG_FILE): the package's paths must be Debian's.
if(CPACK_GENERATOR STREQUAL "DEB" AND NOT CPACK_PACKAGING_INSTALL_PREFIX STREQUAL "/usr")
  message(FATAL_ERROR "the Debian package needs CMAKE_INSTALL_PREFIX=/usr (the presets set it), not "
                      "'${CPACK_PACKAGING_INSTALL_PREFIX}': the unit and the configs would point elsewhere")
endif()
