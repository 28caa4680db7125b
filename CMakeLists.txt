cmake_minimum_required(VERSION 3.20)
project(quatasc VERSION 0.1.0 LANGUAGES CXX)

# quatasc: constraint-based (iTaSC) robot task control with a quaternion orientation
# representation, per-sample QP solvers, and a Bullet contact simulation.
# Layers and targets are described in README.md ("Layout"); each layer depends only on
# the layers before it, and quatasc::core needs nothing but Eigen.

option(QUATASC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(QUATASC_BUILD_BENCHMARKS "Build the programs and micro-benchmarks in benchmarks/" ON)
option(QUATASC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(QUATASC_WITH_HARDWARE "Build quatasc::hardware (ABB EGM, ATI Net F/T over UDP; needs protobuf)" ON)
option(QUATASC_PYTHON "Build the Python module quatasc (pybind11) into <build>/python/quatasc" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# Sanitizer flags, public: code that includes a sanitized build's headers must be compiled
# sanitized too (Eigen, for one, aligns its heap blocks by hand under AddressSanitizer, so a
# matrix allocated in the library and freed in plain code is a bad free).
add_library(quatasc_sanitize INTERFACE)
if(QUATASC_SANITIZE)
  target_compile_options(quatasc_sanitize INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(quatasc_sanitize INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS quatasc_sanitize EXPORT quatascTargets)

# Flags shared by every target of the project (warnings: not a consumer's business).
add_library(quatasc_warnings INTERFACE)
target_compile_options(quatasc_warnings INTERFACE -Wall -Wextra)
target_link_libraries(quatasc_warnings INTERFACE quatasc_sanitize)
install(TARGETS quatasc_warnings EXPORT quatascTargets)

# quatasc_add_library(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per layer / backend, aliased quatasc::<alias>, installed and exported.
function(quatasc_add_library name alias)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  add_library(quatasc::${alias} ALIAS ${name})
  target_compile_features(${name} PUBLIC cxx_std_17)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} quatasc_sanitize PRIVATE quatasc_warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${alias})
  install(TARGETS ${name} EXPORT quatascTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# Backend headers live beside their sources in solvers/<name>/ but are included as
# <quatasc/solvers/<name>/...>, as they are installed; a link in the build tree makes the
# build see the same path.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include/quatasc)
# The one version (project() above), generated into <quatasc/version.hpp>.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/quatasc/version.hpp @ONLY)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/solvers ${PROJECT_BINARY_DIR}/include/quatasc/solvers SYMBOLIC)

add_subdirectory(src)
add_subdirectory(solvers)

# Umbrella target: everything a research program needs.
add_library(quatasc INTERFACE)
add_library(quatasc::quatasc ALIAS quatasc)
target_link_libraries(quatasc INTERFACE quatasc_core quatasc_urdf quatasc_solvers quatasc_sim quatasc_assembly)
if(QUATASC_WITH_HARDWARE)
  target_link_libraries(quatasc INTERFACE quatasc_hardware)
endif()
install(TARGETS quatasc EXPORT quatascTargets)

install(DIRECTORY include/quatasc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/quatasc/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quatasc)
install(DIRECTORY solvers/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quatasc/solvers
        FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/quatasc)
install(EXPORT quatascTargets NAMESPACE quatasc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quatasc)
configure_package_config_file(cmake/quatascConfig.cmake.in
  ${PROJECT_BINARY_DIR}/quatascConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quatasc)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quatascConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quatascConfig.cmake ${PROJECT_BINARY_DIR}/quatascConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quatasc)

include(cmake/docs.cmake)

if(QUATASC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(QUATASC_PYTHON AND QUATASC_SANITIZE)
  # python3 is not built with the sanitizers: it cannot load a sanitized extension.
  message(STATUS "QUATASC_PYTHON: not built with QUATASC_SANITIZE")
elseif(QUATASC_PYTHON)
  add_subdirectory(src/python)
endif()
if(QUATASC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
