# The API reference: `cmake --build build --target docs` writes build/docs/html/index.html from
# the public headers' comments with Doxygen (Debian package doxygen), failing on any warning.
# Without doxygen the target is absent and configuration says so.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(QUATASC_DOCS_DIR ${PROJECT_BINARY_DIR}/docs)
  set(QUATASC_DOCS_MAINPAGE ${PROJECT_SOURCE_DIR}/cmake/api_mainpage.md)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/Doxyfile.in ${QUATASC_DOCS_DIR}/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${QUATASC_DOCS_DIR}
    COMMAND ${DOXYGEN_EXECUTABLE} ${QUATASC_DOCS_DIR}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Doxygen: the API reference in ${QUATASC_DOCS_DIR}/html (warnings fail the build)"
    VERBATIM)
else()
  message(STATUS "doxygen not found: no 'docs' target (apt-get install doxygen)")
endif()
