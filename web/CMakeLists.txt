# The viewer (TypeScript + three.js + uPlot, bundled by esbuild) into <build>/web/dist, served by bikesim-bridge.
# Built when node and npm are there; `npm ci` installs exactly what package-lock.json names into web/node_modules.
find_program(BIKESIM_NODE node)
find_program(BIKESIM_NPM npm)
if(NOT BIKESIM_NODE OR NOT BIKESIM_NPM)
  message(STATUS "viewer: node/npm not found, web/ is not built (bikesim-bridge then serves no page)")
  return()
endif()

file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.ts)
set(viewer_dist ${PROJECT_BINARY_DIR}/web/dist)
set(npm_stamp ${CMAKE_CURRENT_BINARY_DIR}/npm-ci.stamp)
add_custom_command(
  OUTPUT ${npm_stamp}
  COMMAND ${BIKESIM_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${npm_stamp}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "viewer: npm ci (web/package-lock.json)"
  VERBATIM)
add_custom_command(
  OUTPUT ${viewer_dist}/viewer.js ${viewer_dist}/index.html ${viewer_dist}/viewer.css
  COMMAND ${BIKESIM_NODE} build.mjs ${viewer_dist}
  DEPENDS ${npm_stamp} ${viewer_sources} build.mjs index.html viewer.css
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "viewer: esbuild bundle into ${viewer_dist}"
  VERBATIM)
add_custom_target(bikesim_viewer ALL DEPENDS ${viewer_dist}/viewer.js)
install(FILES ${viewer_dist}/index.html ${viewer_dist}/viewer.js ${viewer_dist}/viewer.css
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bikesim/web)
