# The documentation site: `cmake --build build --target docs` writes build/docs/html/index.html with
# Doxygen (Debian package doxygen): every page docs/*.md (docs/index.md is the main page) beside the
# API reference from the public headers' comments, failing on any warning. The page of the programs'
# options (build/docs/generated/program_options.md) is generated from each program's --help at build time
# (cmake/program_options.cmake), so it cannot drift from the programs. Without doxygen the target is
# absent and configuration says so.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(QUATASC_DOCS_DIR ${PROJECT_BINARY_DIR}/docs)
  set(QUATASC_DOCS_GENERATED_DIR ${QUATASC_DOCS_DIR}/generated)
  set(QUATASC_DOCS_MAINPAGE ${PROJECT_SOURCE_DIR}/docs/index.md)
  file(MAKE_DIRECTORY ${QUATASC_DOCS_GENERATED_DIR})
  configure_file(${CMAKE_CURRENT_LIST_DIR}/Doxyfile.in ${QUATASC_DOCS_DIR}/Doxyfile @ONLY)
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E make_directory ${QUATASC_DOCS_DIR}
    COMMAND ${DOXYGEN_EXECUTABLE} ${QUATASC_DOCS_DIR}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Doxygen: the documentation site in ${QUATASC_DOCS_DIR}/html (warnings fail the build)"
    VERBATIM)
  # The programs are defined after this file is included: the options page is added at the end of
  # the top-level directory, when every program target exists.
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL quatasc_add_program_options_page)
else()
  message(STATUS "doxygen not found: no 'docs' target (apt-get install doxygen)")
endif()

# build/docs/generated/program_options.md from the --help of every program this build has. Part of
# ALL (it only runs --help), so that the docs tests find it after a plain build.
function(quatasc_add_program_options_page)
  set(page ${QUATASC_DOCS_GENERATED_DIR}/program_options.md)
  set(programs)
  set(depends)
  foreach(program quatasc-bench quatasc-qp quatasc-fk quatasc-qp-count quatasc-sim-bench quatasc-sim-robot
                  quatasc-egm-link-bench quatasc-hierarchy-microbench quatasc-run-profile)
    if(TARGET ${program})
      list(APPEND programs "${program}=$<TARGET_FILE:${program}>")
      list(APPEND depends ${program})
    endif()
  endforeach()
  string(REPLACE ";" "|" programs "${programs}")
  add_custom_command(OUTPUT ${page}
    COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${programs}" -DOUTPUT=${page} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -P ${PROJECT_SOURCE_DIR}/cmake/program_options.cmake
    DEPENDS ${depends} ${PROJECT_SOURCE_DIR}/cmake/program_options.cmake
    COMMENT "The programs' options page from their --help"
    VERBATIM)
  add_custom_target(docs_program_options ALL DEPENDS ${page})
  add_dependencies(docs docs_program_options)
endfunction()
