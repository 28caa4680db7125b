# The interop test with ABB's PC-side EGM library abb_libegm (ros-industrial, BSD-3), built
# from its source only when QUATASC_ABB_LIBEGM_DIR names it; the library is never copied into
# the project. The environment variable of the same name sets the cache variable at every
# configure (CI exports it in .ci/run, pointing at the shared interop folder beside the
# clone), so that it also takes effect in a build folder configured before.
if(DEFINED ENV{QUATASC_ABB_LIBEGM_DIR})
  set(QUATASC_ABB_LIBEGM_DIR "$ENV{QUATASC_ABB_LIBEGM_DIR}" CACHE PATH
      "abb_libegm's source folder: builds the libegm interop test (empty: no test)" FORCE)
else()
  set(QUATASC_ABB_LIBEGM_DIR "" CACHE PATH "abb_libegm's source folder: builds the libegm interop test (empty: no test)")
endif()

if(QUATASC_ABB_LIBEGM_DIR STREQUAL "")
  message(STATUS "libegm interop test left out: QUATASC_ABB_LIBEGM_DIR is not set")
  return()
endif()
if(NOT EXISTS ${QUATASC_ABB_LIBEGM_DIR}/include/abb_libegm/egm_controller_interface.h)
  message(WARNING "libegm interop test left out: QUATASC_ABB_LIBEGM_DIR=${QUATASC_ABB_LIBEGM_DIR} holds no "
                  "abb_libegm source (include/abb_libegm/egm_controller_interface.h is missing)")
  return()
endif()
if(NOT TARGET quatasc-sim-robot)
  message(STATUS "libegm interop test left out: quatasc-sim-robot is not built")
  return()
endif()
find_package(Boost 1.74 REQUIRED COMPONENTS system thread regex)
find_package(Protobuf REQUIRED)
message(STATUS "libegm interop test: abb_libegm from ${QUATASC_ABB_LIBEGM_DIR}")

# libegm's own CMake build (plain CMake, static), in this build folder.
include(ExternalProject)
set(QUATASC_LIBEGM_BUILD ${CMAKE_CURRENT_BINARY_DIR}/abb_libegm-build)
ExternalProject_Add(quatasc_abb_libegm
  SOURCE_DIR ${QUATASC_ABB_LIBEGM_DIR}
  BINARY_DIR ${QUATASC_LIBEGM_BUILD}
  CMAKE_ARGS -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=OFF
             -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${QUATASC_LIBEGM_BUILD}/libabb_libegm.a
  LOG_CONFIGURE TRUE LOG_BUILD TRUE LOG_OUTPUT_ON_FAILURE TRUE)

add_executable(quatasc_hardware_libegm_interop_test ${CMAKE_CURRENT_SOURCE_DIR}/libegm_interop_test.cpp)
add_dependencies(quatasc_hardware_libegm_interop_test quatasc_abb_libegm quatasc-sim-robot)
# Not quatasc_hardware: libegm's generated egm.pb.cc defines the same abb::egm messages.
target_include_directories(quatasc_hardware_libegm_interop_test SYSTEM PRIVATE
  ${QUATASC_ABB_LIBEGM_DIR}/include ${QUATASC_LIBEGM_BUILD})
target_compile_definitions(quatasc_hardware_libegm_interop_test PRIVATE ABB_LIBEGM_STATIC_DEFINE
  BOOST_BIND_GLOBAL_PLACEHOLDERS QUATASC_SIM_ROBOT="$<TARGET_FILE:quatasc-sim-robot>"
  QUATASC_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(quatasc_hardware_libegm_interop_test PRIVATE ${QUATASC_LIBEGM_BUILD}/libabb_libegm.a
  Boost::thread Boost::system Boost::regex protobuf::libprotobuf Threads::Threads GTest::gtest_main quatasc_warnings)
gtest_discover_tests(quatasc_hardware_libegm_interop_test DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS hardware RUN_SERIAL TRUE TIMEOUT 60)
