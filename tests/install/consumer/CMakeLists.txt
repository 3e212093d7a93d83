# A code embedding the gouge kernel, as a user would write it.
cmake_minimum_required(VERSION 3.25)
project(gouge_consumer CXX)
find_package(gouge 0.1 REQUIRED)
add_executable(collide collide.cpp)
target_link_libraries(collide PRIVATE gouge::kernel)
