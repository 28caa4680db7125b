find_package(GTest REQUIRED)
include(GoogleTest)

# Tests find data through this definition, so they run from any working directory.
set(QUATASC_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
# A folder outside the repository whose data/maros_meszaros_pd/ the Python QP tests read
# (tests/python/test_qp.py), when given: from the environment variable of the same name
# (.ci/run exports it), which sets the cache variable at every configure, or -D. Empty: they
# read the repository's copy of the set, data/reference/maros_meszaros.
set(QUATASC_SHARED_DIR "" CACHE PATH "folder with data/maros_meszaros_pd/ for the QP tests (empty: the repository's copy)")
if(DEFINED ENV{QUATASC_SHARED_DIR})
  set(QUATASC_SHARED_DIR "$ENV{QUATASC_SHARED_DIR}" CACHE PATH "folder with data/maros_meszaros_pd/ for the QP tests (empty: the repository's copy)" FORCE)
endif()
if(QUATASC_SHARED_DIR AND NOT IS_DIRECTORY "${QUATASC_SHARED_DIR}/data/maros_meszaros_pd")
  message(STATUS "QUATASC_SHARED_DIR=${QUATASC_SHARED_DIR} has no data/maros_meszaros_pd: the QP tests read the repository's copy")
endif()

# Shared test helpers (counting allocator, finite differences, random numbers).
file(GLOB QUATASC_TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
list(FILTER QUATASC_TEST_SUPPORT_SOURCES EXCLUDE REGEX ".*/support/pseudoinverse\\.cpp$")
add_library(quatasc_test_support STATIC ${QUATASC_TEST_SUPPORT_SOURCES})
target_include_directories(quatasc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quatasc_test_support PUBLIC quatasc_geometry GTest::gtest PRIVATE quatasc_warnings)
# The weighted pseudoinverse of eq. (12) as a reference computation (support/pseudoinverse.hpp),
# its own library so that only the tests that compare against it link it.
add_library(quatasc_test_pseudoinverse STATIC ${CMAKE_CURRENT_SOURCE_DIR}/support/pseudoinverse.cpp)
target_include_directories(quatasc_test_pseudoinverse PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quatasc_test_pseudoinverse PUBLIC Eigen3::Eigen PRIVATE quatasc_warnings)

# quatasc_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...])
# A test whose quatasc library is not built (QUATASC_WITH_SIM / _IPOPT / _HARDWARE OFF) is
# left out, and configuration says which.
function(quatasc_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  foreach(lib IN LISTS ARG_LIBS)
    if(lib MATCHES "^quatasc_" AND NOT TARGET ${lib})
      message(STATUS "test ${name} left out: ${lib} is not built")
      return()
    endif()
  endforeach()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE quatasc_test_support ${ARG_LIBS} GTest::gtest_main quatasc_warnings)
  target_compile_definitions(${name} PRIVATE
    QUATASC_TEST_DATA_DIR="${QUATASC_TEST_DATA_DIR}"
    QUATASC_BINARY_DIR="${PROJECT_BINARY_DIR}"
    QUATASC_TEST_WITH_IPOPT=$<BOOL:${QUATASC_WITH_IPOPT}>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

foreach(layer style support_test geometry robot chain task qp solvers controller sim assembly study hardware umbrella benchmarks hostile fuzz install python docs viewer slurm)
  if(NOT QUATASC_WITH_SIM AND layer MATCHES "^(sim|assembly|study|umbrella|viewer|slurm)$")
    continue()  # these test the simulation and the layers on it, not built
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

# The API reference (cmake/docs.cmake) builds from the public headers with no Doxygen warning
# (its Doxyfile fails on any): a header comment that Doxygen misreads fails here, not later.
if(TARGET docs)
  add_test(NAME docs.api_reference_without_warnings COMMAND ${DOXYGEN_EXECUTABLE} ${QUATASC_DOCS_DIR}/Doxyfile
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.api_reference_without_warnings PROPERTIES LABELS docs TIMEOUT 300)
endif()
