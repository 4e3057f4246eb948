# A project outside echoloc using its installed package (tests/install/check.cmake builds it).
cmake_minimum_required(VERSION 3.20)
project(echoloc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(echoloc 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE echoloc::echoloc)
