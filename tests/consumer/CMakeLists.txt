# A downstream project that uses an installed scanmend through find_package(scanmend).
cmake_minimum_required(VERSION 3.25)
project(scanmend_consumer LANGUAGES CXX)
find_package(scanmend 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE scanmend::scanmend)
