# A project outside the lot tree that uses an installed lot through find_package.
cmake_minimum_required(VERSION 3.18)
project(lot_consumer LANGUAGES C CXX)

find_package(lot 0.1 REQUIRED)

add_executable(consumer_c main.c)
target_link_libraries(consumer_c PRIVATE lot::lot)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99)

add_executable(consumer_c_static main.c)
target_link_libraries(consumer_c_static PRIVATE lot::lot_static)
set_target_properties(consumer_c_static PROPERTIES C_STANDARD 99)

add_executable(consumer_cpp main.cpp)
target_link_libraries(consumer_cpp PRIVATE lot::lot)
target_compile_features(consumer_cpp PRIVATE cxx_std_17)
