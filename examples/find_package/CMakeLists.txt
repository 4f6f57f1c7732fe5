# A project outside this tree that uses an installed tentacles through find_package.
cmake_minimum_required(VERSION 3.25)
project(tentacles_consumer LANGUAGES CXX)
find_package(tentacles 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE tentacles::tentacles)
