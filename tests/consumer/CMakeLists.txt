# A project outside duet that uses it through find_package(duet) (test install.find_package).
cmake_minimum_required(VERSION 3.25)
project(consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(duet REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer duet::core duet::sim)
target_compile_definitions(consumer PRIVATE DUET_PREFIX="${CMAKE_PREFIX_PATH}")
