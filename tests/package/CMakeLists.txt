# Label `package`: the Debian package of this build tree (CPack, packaging/) and what it is made of.
set(BIKESIM_DEB_FILE ${PROJECT_BINARY_DIR}/bikesim_${PROJECT_VERSION}_amd64.deb CACHE INTERNAL "")
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME package.build COMMAND cpack -G DEB --config ${PROJECT_BINARY_DIR}/CPackConfig.cmake
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(package.build PROPERTIES LABELS package FIXTURES_SETUP bikesim_deb TIMEOUT 300)
  add_test(NAME package.contents COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_deb.sh ${BIKESIM_DEB_FILE})
  set_tests_properties(package.contents PROPERTIES LABELS package FIXTURES_REQUIRED bikesim_deb)
  add_test(NAME package.lintian COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lintian.sh ${BIKESIM_DEB_FILE})
  set_tests_properties(package.lintian PROPERTIES LABELS package FIXTURES_REQUIRED bikesim_deb TIMEOUT 300)
endif()
# Man pages and completions are generated from --help: every option of --help is in them, groff has no complaint.
add_test(NAME package.manpages COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_manpages.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package.manpages PROPERTIES LABELS package)
add_test(NAME package.completion COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_completion.sh ${PROJECT_BINARY_DIR})
set_tests_properties(package.completion PROPERTIES LABELS package)
# --version: a dirty tree says so; outside git the commit is "unknown".
add_test(NAME package.version_dirty
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_version_dirty.sh ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND})
set_tests_properties(package.version_dirty PROPERTIES LABELS package)
