# CPack DEB settings of the bikesim package (included by packaging/CMakeLists.txt).
# Files: the install() rules of the project. Dependencies: dpkg-shlibdeps on the installed programs (only systemd is
# named by hand: the maintainer scripts run systemd-sysusers and systemd-tmpfiles). Conffiles: everything installed
# under ${sysconfdir}/bikesim (listed here from config/, the same rule as the install() of CMakeLists.txt).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME bikesim)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "bikesim")
set(CPACK_PACKAGE_CONTACT "bikesim maintainers <bikesim-maintainers@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "model-based haptic bicycle simulator daemon")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "bikesimd turns a fixed-base bicycle rig into a haptic bicycle simulator: every\n"
    "millisecond it reads the steer torque, steer angle and wheel speed, runs the\n"
    "linearized Whipple bicycle model with a Kalman filter and commands the steering\n"
    "motor of a CiA 402 drive over SocketCAN, so that the rider feels the steer\n"
    "dynamics of the virtual bicycle. It runs as a systemd service with a real-time\n"
    "thread, publishes every cycle to a shared-memory ring for local tools and the\n"
    "pose over DDS for a visualization.\n"
    "\n"
    "This package ships the daemon, bikesimctl (watch and control it), bikesim\n"
    "(the model and simulation offline), bikesim-rig (a CAN rig emulator), the\n"
    "systemd unit and the configuration in /etc/bikesim.")
string(REPLACE ";" "" CPACK_DEBIAN_PACKAGE_DESCRIPTION "${CPACK_DEBIAN_PACKAGE_DESCRIPTION}")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR})
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_CURRENT_SOURCE_DIR}/cpack_checks.cmake)

# conffiles: every file installed under ${sysconfdir}/bikesim.
set(conffiles_text "")
foreach(c IN LISTS BIKESIM_SHIPPED_CONFIGS)  # the install(FILES) list of CMakeLists.txt
  get_filename_component(name ${c} NAME)
  string(APPEND conffiles_text "${CMAKE_INSTALL_FULL_SYSCONFDIR}/bikesim/${name}\n")
endforeach()
set(control_dir ${PROJECT_BINARY_DIR}/packaging/control)
file(WRITE ${control_dir}/conffiles "${conffiles_text}")
foreach(script postinst prerm postrm)
  configure_file(debian/${script}.in ${control_dir}/${script} @ONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${control_dir}/conffiles ${control_dir}/postinst ${control_dir}/prerm ${control_dir}/postrm)

include(CPack)
