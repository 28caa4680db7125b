# The replay page's viewer (src/viewer): three.js and urdf-loader from npm (pinned by
# src/viewer/package-lock.json, installed by `npm ci`, which .ci/setup runs), bundled by
# esbuild into <build>/viewer/replay_template.html, which every run fills with its log
# (replay.html beside log.csv). Installed into <datadir>/quatasc/viewer/.
find_program(QUATASC_NODE node)
find_program(QUATASC_NPM npm)
set(QUATASC_VIEWER_SOURCE_DIR ${PROJECT_SOURCE_DIR}/src/viewer)
set(quatasc_viewer_default OFF)
if(QUATASC_NODE AND QUATASC_NPM AND EXISTS ${QUATASC_VIEWER_SOURCE_DIR}/node_modules/.package-lock.json)
  set(quatasc_viewer_default ON)
endif()
option(QUATASC_WITH_VIEWER "Build the replay page's viewer (needs node, npm and `npm ci` in src/viewer)"
       ${quatasc_viewer_default})
set(QUATASC_VIEWER_BUILD_DIR "")
if(QUATASC_WITH_VIEWER)
  if(NOT QUATASC_NODE OR NOT EXISTS ${QUATASC_VIEWER_SOURCE_DIR}/node_modules/.package-lock.json)
    message(FATAL_ERROR "QUATASC_WITH_VIEWER: needs node and src/viewer/node_modules: run "
                        "`npm ci --prefix src/viewer` (.ci/setup does), or configure with -DQUATASC_WITH_VIEWER=OFF")
  endif()
  set(QUATASC_VIEWER_BUILD_DIR ${PROJECT_BINARY_DIR}/viewer)
  file(GLOB quatasc_viewer_sources CONFIGURE_DEPENDS ${QUATASC_VIEWER_SOURCE_DIR}/js/*.js)
  add_custom_command(
    OUTPUT ${QUATASC_VIEWER_BUILD_DIR}/replay_template.html
    COMMAND ${QUATASC_NODE} ${QUATASC_VIEWER_SOURCE_DIR}/build.mjs ${QUATASC_VIEWER_BUILD_DIR}
    DEPENDS ${quatasc_viewer_sources} ${QUATASC_VIEWER_SOURCE_DIR}/build.mjs ${QUATASC_VIEWER_SOURCE_DIR}/template.html
            ${QUATASC_VIEWER_SOURCE_DIR}/package-lock.json
    COMMENT "viewer: esbuild bundle -> viewer/replay_template.html"
    VERBATIM)
  add_custom_target(quatasc_viewer ALL DEPENDS ${QUATASC_VIEWER_BUILD_DIR}/replay_template.html)
  install(FILES ${QUATASC_VIEWER_BUILD_DIR}/replay_template.html DESTINATION ${CMAKE_INSTALL_DATADIR}/quatasc/viewer)
  message(STATUS "QUATASC_WITH_VIEWER: ON (runs write replay.html)")
else()
  message(STATUS "QUATASC_WITH_VIEWER: OFF (runs write no replay.html)")
endif()
