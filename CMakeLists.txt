cmake_minimum_required(VERSION 3.20)
project(quatasc VERSION 0.1.0 LANGUAGES CXX)

# quatasc: constraint-based (iTaSC) robot task control with a quaternion orientation
# representation, per-sample QP solvers, and a Bullet contact simulation.
# Layers and targets are described in `docs/architecture.md#layers`; each layer depends only on
# the layers before it, and quatasc::core needs nothing but Eigen.

option(QUATASC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(QUATASC_BUILD_BENCHMARKS "Build the programs and micro-benchmarks in benchmarks/" ON)
option(QUATASC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(QUATASC_WITH_IPOPT "Build the Ipopt QP backend (the reference solver; needs coinor-libipopt-dev)" ON)
option(QUATASC_WITH_SIM "Build quatasc::sim and quatasc::assembly (the Bullet scene, task files, the runner) and the programs on them" ON)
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
  # Line tables only in RelWithDebInfo, CI's sanitized build (after its -g; the project's own
  # targets, not exported): a sanitizer's report needs functions, files and lines, not types
  # and variables, and full debug info was about 30 % of that tree's compile time on two cores.
  add_compile_options($<$<CONFIG:RelWithDebInfo>:-g1>)
endif()
install(TARGETS quatasc_sanitize EXPORT quatasc_coreTargets)

# Flags shared by every target of the project (warnings: not a consumer's business).
add_library(quatasc_warnings INTERFACE)
target_compile_options(quatasc_warnings INTERFACE -Wall -Wextra)
target_link_libraries(quatasc_warnings INTERFACE quatasc_sanitize)
install(TARGETS quatasc_warnings EXPORT quatasc_coreTargets)

# The package's components, each with its own export set (quatasc_<component>Targets.cmake),
# so that find_package(quatasc COMPONENTS core) needs Eigen alone: core, urdf (urdfdom),
# solvers (Ipopt when QUATASC_WITH_IPOPT), sim (Bullet, yaml-cpp), assembly, study (sweeps,
# statistics, reports; on assembly), hardware (protobuf).
set(QUATASC_COMPONENTS core urdf solvers)
if(QUATASC_WITH_SIM)
  list(APPEND QUATASC_COMPONENTS sim assembly study)
endif()
if(QUATASC_WITH_HARDWARE)
  list(APPEND QUATASC_COMPONENTS hardware)
endif()

# quatasc_add_library(<name> <alias> SOURCES ... [COMPONENT c] [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per layer / backend, aliased quatasc::<alias>, installed and exported in the
# export set of its package component (COMPONENT, default: the directory's QUATASC_COMPONENT).
function(quatasc_add_library name alias)
  cmake_parse_arguments(ARG "" "COMPONENT" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_COMPONENT)
    set(ARG_COMPONENT ${QUATASC_COMPONENT})
  endif()
  if(NOT ARG_COMPONENT IN_LIST QUATASC_COMPONENTS)
    message(FATAL_ERROR "quatasc_add_library(${name}): component '${ARG_COMPONENT}' is not one of [${QUATASC_COMPONENTS}]")
  endif()
  add_library(${name} ${ARG_SOURCES})
  add_library(quatasc::${alias} ALIAS ${name})
  target_compile_features(${name} PUBLIC cxx_std_17)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} quatasc_sanitize PRIVATE quatasc_warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${alias})
  install(TARGETS ${name} EXPORT quatasc_${ARG_COMPONENT}Targets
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

include(cmake/viewer.cmake)
include(cmake/quatascExtension.cmake)  # quatasc_add_extension()
add_subdirectory(src)
add_subdirectory(solvers)

# Umbrella target: everything a research program needs.
add_library(quatasc INTERFACE)
add_library(quatasc::quatasc ALIAS quatasc)
foreach(component IN LISTS QUATASC_COMPONENTS)
  target_link_libraries(quatasc INTERFACE quatasc_${component})
endforeach()
install(TARGETS quatasc EXPORT quatascTargets)

install(DIRECTORY include/quatasc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/quatasc/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quatasc)
install(DIRECTORY solvers/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/quatasc/solvers
        FILES_MATCHING PATTERN "*.hpp")
# The data (robots, scenes, tasks) under <prefix>/share/quatasc; an installed program finds it
# relative to itself (robot::data_directory()), a CMake consumer through quatasc_DATA_DIR.
set(QUATASC_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/quatasc)
install(DIRECTORY data/robots data/scenes data/tasks DESTINATION ${QUATASC_INSTALL_DATA_DIR})
# One targets file per component, plus quatascTargets.cmake for the umbrella target (loaded
# when every built component is); quatascConfig.cmake finds each component's dependencies.
foreach(component IN LISTS QUATASC_COMPONENTS)
  install(EXPORT quatasc_${component}Targets NAMESPACE quatasc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quatasc)
endforeach()
install(EXPORT quatascTargets NAMESPACE quatasc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quatasc)
configure_package_config_file(cmake/quatascConfig.cmake.in
  ${PROJECT_BINARY_DIR}/quatascConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quatasc
  PATH_VARS QUATASC_INSTALL_DATA_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quatascConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quatascConfig.cmake ${PROJECT_BINARY_DIR}/quatascConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/quatascExtension.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quatasc)

include(cmake/docs.cmake)

if(QUATASC_BUILD_TESTS OR QUATASC_BUILD_BENCHMARKS)
  add_subdirectory(tests/fixtures)  # shared by the tests and the micro-benchmarks
endif()
if(QUATASC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(QUATASC_PYTHON AND QUATASC_SANITIZE)
  # python3 is not built with the sanitizers: it cannot load a sanitized extension.
  message(STATUS "QUATASC_PYTHON: not built with QUATASC_SANITIZE")
elseif(QUATASC_PYTHON AND NOT QUATASC_WITH_SIM)
  message(STATUS "QUATASC_PYTHON: not built without QUATASC_WITH_SIM (the module wraps the assembly layer)")
elseif(QUATASC_PYTHON)
  add_subdirectory(src/python)
endif()
if(QUATASC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
