# A project outside fednav's tree that uses the installed package:
#   cmake --install build --prefix PREFIX
#   cmake -S examples/external -B build-external -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-external
# (scripts/check_package.sh does this in CI).
cmake_minimum_required(VERSION 3.25)
project(fednav_external_example LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(fednav 0.1 REQUIRED)
add_executable(navigate ../navigate.cpp)
target_link_libraries(navigate PRIVATE fednav::pipeline)
