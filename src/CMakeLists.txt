# quatasc::core — geometry, robot model (kinematics, inertia), feature chains, task
# constraints, the QP data types and the per-sample controller; Eigen only.
# Each layer is its own library so that a layer links only what it stands on; the
# interface target quatasc::core joins them. Sources are globbed per layer folder, so the
# folder is the one place to add a file.
set(QUATASC_COMPONENT core)
function(quatasc_add_layer layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  list(FILTER sources EXCLUDE REGEX ".*/robot/urdf\\.cpp$")
  quatasc_add_library(quatasc_${layer} ${layer} SOURCES ${sources} PUBLIC_DEPS ${ARGN})
endfunction()

quatasc_add_layer(geometry Eigen3::Eigen)
quatasc_add_layer(robot quatasc_geometry)
quatasc_add_layer(chain quatasc_geometry)
quatasc_add_layer(task quatasc_chain)
quatasc_add_layer(qp Eigen3::Eigen)
quatasc_add_layer(controller quatasc_robot quatasc_task quatasc_qp)
# robot::data_directory(): <prefix>/<datadir>/quatasc of an installed program, else this
# source tree's data/ (for build-tree programs).
target_compile_definitions(quatasc_robot PRIVATE QUATASC_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  QUATASC_INSTALL_DATA_SUBDIR="${CMAKE_INSTALL_DATADIR}/quatasc")

add_library(quatasc_core INTERFACE)
add_library(quatasc::core ALIAS quatasc_core)
set_target_properties(quatasc_core PROPERTIES EXPORT_NAME core)
target_link_libraries(quatasc_core INTERFACE
  quatasc_geometry quatasc_robot quatasc_chain quatasc_task quatasc_qp quatasc_controller)
install(TARGETS quatasc_core EXPORT quatasc_coreTargets)

# The URDF loader is the one robot/ file that needs urdfdom: it is its own target.
pkg_check_modules(QUATASC_DEP_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
quatasc_add_library(quatasc_urdf urdf COMPONENT urdf
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/robot/urdf.cpp
  PUBLIC_DEPS quatasc_robot
  PRIVATE_DEPS PkgConfig::QUATASC_DEP_URDFDOM)

if(QUATASC_WITH_SIM)
  # quatasc::sim — Bullet (double precision) contact scene, servo and F/T sensor models.
  find_package(yaml-cpp REQUIRED)
  pkg_check_modules(QUATASC_DEP_BULLET REQUIRED IMPORTED_TARGET bullet-float64)
  file(GLOB QUATASC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
  quatasc_add_library(quatasc_sim sim COMPONENT sim
    SOURCES ${QUATASC_SIM_SOURCES}
    PUBLIC_DEPS quatasc_robot
    PRIVATE_DEPS PkgConfig::QUATASC_DEP_BULLET yaml-cpp)
  # src/yaml/yaml_values.hpp: the YAML value rules shared (internal, header only) by the
  # scene loader and the task-file loader.
  target_include_directories(quatasc_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

  # quatasc::assembly — task files (YAML), state machine, scenario runner, logs.
  file(GLOB QUATASC_ASSEMBLY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assembly/*.cpp)
  quatasc_add_library(quatasc_assembly assembly COMPONENT assembly
    SOURCES ${QUATASC_ASSEMBLY_SOURCES}
    PUBLIC_DEPS quatasc_core quatasc_urdf quatasc_solvers quatasc_sim
    PRIVATE_DEPS yaml-cpp)
  target_include_directories(quatasc_assembly PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # assembly::load_extension() (dlopen; docs/extending.md#extensions).
  target_link_libraries(quatasc_assembly PRIVATE ${CMAKE_DL_LIBS})
  # The replay page's template (cmake/viewer.cmake): installed, else the build tree's.
  target_compile_definitions(quatasc_assembly PRIVATE QUATASC_BUILD_VIEWER_DIR="${QUATASC_VIEWER_BUILD_DIR}"
    QUATASC_INSTALL_VIEWER_SUBDIR="${CMAKE_INSTALL_DATADIR}/quatasc/viewer")

  # quatasc::study — sweeps of solvers x redundancy resolutions x representations x seeds,
  # their statistics and reports (compare.csv / .md / .json, plots), and the tuner (tuning
  # files, NLopt's derivative-free search, tunes of task files); above assembly.
  # NLopt's C library (libnlopt-dev) under its C++ header nlopt.hpp (libnlopt-cxx-dev).
  find_package(NLopt REQUIRED)
  file(GLOB QUATASC_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp)
  quatasc_add_library(quatasc_study study COMPONENT study
    SOURCES ${QUATASC_STUDY_SOURCES}
    PUBLIC_DEPS quatasc_assembly Threads::Threads
    PRIVATE_DEPS yaml-cpp NLopt::nlopt)
  target_include_directories(quatasc_study PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # The build's git commit for compare.json's origin and sweep.csv, read at every build
  # (cmake/build_commit.cmake; "unknown (not a git checkout)" outside one): a generated
  # source, rewritten only when the commit or the changes since it change.
  find_package(Git QUIET)
  set(QUATASC_BUILD_COMMIT_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/study_generated/build_commit.cpp)
  set(QUATASC_BUILD_COMMIT_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DOUTPUT=${QUATASC_BUILD_COMMIT_SOURCE} -DGIT=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/build_commit.cmake)
  execute_process(COMMAND ${QUATASC_BUILD_COMMIT_COMMAND})  # so that the source exists before the first build
  add_custom_target(quatasc_build_commit COMMAND ${QUATASC_BUILD_COMMIT_COMMAND}
                    BYPRODUCTS ${QUATASC_BUILD_COMMIT_SOURCE} VERBATIM)
  target_sources(quatasc_study PRIVATE ${QUATASC_BUILD_COMMIT_SOURCE})
  add_dependencies(quatasc_study quatasc_build_commit)
  target_compile_definitions(quatasc_study PRIVATE QUATASC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
endif()

# quatasc::hardware — ABB EGM and ATI Net F/T (RDT) clients over UDP. Needs protobuf
# (egm.proto, compiled by protoc at build time); independent of sim/ and of Bullet.
if(QUATASC_WITH_HARDWARE)
  find_package(Protobuf REQUIRED)
  set(QUATASC_EGM_GEN ${CMAKE_CURRENT_BINARY_DIR}/hardware_generated)
  file(MAKE_DIRECTORY ${QUATASC_EGM_GEN})
  add_custom_command(
    OUTPUT ${QUATASC_EGM_GEN}/egm.pb.cc ${QUATASC_EGM_GEN}/egm.pb.h
    COMMAND protobuf::protoc --cpp_out=${QUATASC_EGM_GEN} -I ${CMAKE_CURRENT_SOURCE_DIR}/hardware
            ${CMAKE_CURRENT_SOURCE_DIR}/hardware/egm.proto
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hardware/egm.proto protobuf::protoc
    COMMENT "protoc: egm.proto"
    VERBATIM)
  file(GLOB QUATASC_HARDWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hardware/*.cpp)
  quatasc_add_library(quatasc_hardware hardware COMPONENT hardware
    SOURCES ${QUATASC_HARDWARE_SOURCES} ${QUATASC_EGM_GEN}/egm.pb.cc
    PUBLIC_DEPS Eigen3::Eigen
    PRIVATE_DEPS protobuf::libprotobuf)
  target_include_directories(quatasc_hardware PRIVATE ${QUATASC_EGM_GEN})
  # Boost.Beast, Asio and PropertyTree (header-only, Debian's libboost-dev): the Net F/T
  # calibration read over HTTP. Headers only, so that the installed package needs no Boost target.
  find_package(Boost 1.74 REQUIRED)
  target_include_directories(quatasc_hardware SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
endif()

# quatasc::robot_link — the assembly over the network: the EGM + RDT plant of `quatasc-bench
# run --hardware egm` and the loopback robot (quatasc-sim-robot's server). A layer of its own
# on assembly/ and hardware/, so that each of those stays independent of the other. Built
# for the programs and tests; not installed (no package component yet).
if(QUATASC_WITH_SIM AND QUATASC_WITH_HARDWARE)
  file(GLOB QUATASC_ROBOT_LINK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/robot_link/*.cpp)
  add_library(quatasc_robot_link STATIC ${QUATASC_ROBOT_LINK_SOURCES})
  target_compile_features(quatasc_robot_link PUBLIC cxx_std_17)
  target_include_directories(quatasc_robot_link PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
  target_link_libraries(quatasc_robot_link PUBLIC quatasc_assembly quatasc_hardware quatasc_sanitize
                        PRIVATE quatasc_warnings)
endif()
