# quatasc-run-profile: where one assembly run's wall time goes (set-up parts, controller vs
# simulation, Bullet's profile zones inside the physics step), median over drawn poses,
# with a per-run fingerprint for bit-for-bit checks of simulation changes.
find_package(PkgConfig REQUIRED)
pkg_check_modules(QUATASC_PROFILE_BULLET REQUIRED IMPORTED_TARGET bullet-float64)  # its profile-zone hooks
add_executable(quatasc-run-profile ${CMAKE_CURRENT_LIST_DIR}/run_profile.cpp)
target_link_libraries(quatasc-run-profile PRIVATE quatasc_assembly quatasc_sim PkgConfig::QUATASC_PROFILE_BULLET
                      Boost::program_options quatasc_warnings)
target_compile_definitions(quatasc-run-profile PRIVATE QUATASC_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
