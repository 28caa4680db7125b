# The docs' code blocks and cross-references are tests (docs/testing.md#doc-blocks,
# docs/testing.md#cross-references), label docs: one test per page of docs/ and the README.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "python3 not found: the docs' code blocks are not tested")
  return()
endif()
file(GLOB quatasc_doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
foreach(page ${PROJECT_SOURCE_DIR}/README.md ${quatasc_doc_pages})
  get_filename_component(page_name ${page} NAME_WE)
  add_test(NAME docs.page.${page_name}
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_blocks.py ${page}
      --source-dir ${PROJECT_SOURCE_DIR} --build-dir ${PROJECT_BINARY_DIR} --python ${Python3_EXECUTABLE})
  set_tests_properties(docs.page.${page_name} PROPERTIES LABELS docs TIMEOUT 600)
endforeach()
add_test(NAME docs.cross_references
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_cross_references.py --root ${PROJECT_SOURCE_DIR}
    --generated-dir ${PROJECT_BINARY_DIR}/docs/generated)
add_test(NAME docs.cross_references_find_a_planted_bad_one
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_cross_references.py
    --root ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/planted
    --expect-broken "src/code.cpp:2: docs/guide.md#the-walk-of-one-sample"
    --expect-broken "src/code.cpp:3: DESIGN §"
    --expect-broken "docs/guide.md:5: (#not-a-heading)")
set_tests_properties(docs.cross_references docs.cross_references_find_a_planted_bad_one PROPERTIES LABELS docs TIMEOUT 60)

# The C++ guide's code blocks (docs/cpp_guide.md), compiled and run from the source tree, whose
# relative paths the blocks use.
if(TARGET quatasc_assembly)
  add_executable(docs_cpp_guide_test cpp_guide_test.cpp)
  target_link_libraries(docs_cpp_guide_test PRIVATE quatasc::quatasc GTest::gtest_main quatasc_warnings)
  gtest_discover_tests(docs_cpp_guide_test DISCOVERY_TIMEOUT 60 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS docs)
endif()
