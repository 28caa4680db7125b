# Research programs as they would use an installed quatasc: find_package, then `consumer`
# links the core and the URDF loader, nothing else, and `consumer_umbrella` includes only
# <quatasc/quatasc.hpp> and links quatasc::quatasc.
cmake_minimum_required(VERSION 3.20)
project(quatasc_consumer LANGUAGES CXX)

find_package(quatasc REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE quatasc::core quatasc::urdf)

add_executable(consumer_umbrella umbrella.cpp)
target_link_libraries(consumer_umbrella PRIVATE quatasc::quatasc)
