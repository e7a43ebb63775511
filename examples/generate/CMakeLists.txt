# A consumer of the installed sigcl package: cmake -S examples/generate -B B
#   -DCMAKE_PREFIX_PATH=<prefix of `cmake --install`>
cmake_minimum_required(VERSION 3.18)
project(sigcl_example_generate LANGUAGES CXX)
find_package(sigcl 0.1 REQUIRED)
add_executable(generate_demo main.cpp)
target_compile_features(generate_demo PRIVATE cxx_std_17)
target_link_libraries(generate_demo PRIVATE sigcl::sigcl)
