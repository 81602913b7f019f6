# The examples, built on their own against an installed prism:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/where/prism/is/installed
#   cmake --build build-examples && ./build-examples/hello_prism
# (Inside the prism tree they are built by the top-level CMakeLists.txt, PRISM_BUILD_EXAMPLES.)
cmake_minimum_required(VERSION 3.25)
project(prism_examples LANGUAGES CXX)

find_package(prism 0.1 REQUIRED)

add_executable(hello_prism hello_prism.cpp)
target_link_libraries(hello_prism PRIVATE prism::prism)
