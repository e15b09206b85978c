# A program outside the graspx tree that uses the installed package:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-consumer && build-consumer/graspx_consumer
cmake_minimum_required(VERSION 3.22)
project(graspx_consumer LANGUAGES CXX)

find_package(graspx 0.1 REQUIRED)

add_executable(graspx_consumer main.cpp)
target_link_libraries(graspx_consumer PRIVATE graspx::graspx)
target_compile_features(graspx_consumer PRIVATE cxx_std_20)
