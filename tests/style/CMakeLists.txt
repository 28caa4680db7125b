# The code's style is the repository's .clang-format (Google's, 120 columns): this test fails on a
# tracked C++ file that clang-format would change.
add_test(NAME style.clang_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(style.clang_format PROPERTIES LABELS style TIMEOUT 120)
