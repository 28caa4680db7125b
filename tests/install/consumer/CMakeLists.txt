# A research program as it would use an installed quatasc: find_package, link the core
# and the URDF loader, nothing else.
cmake_minimum_required(VERSION 3.20)
project(quatasc_consumer LANGUAGES CXX)

find_package(quatasc REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE quatasc::core quatasc::urdf)
