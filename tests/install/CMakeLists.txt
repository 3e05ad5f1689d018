# A program built the way a user builds one against an installed damperlab
# (tests/install/test_install.sh configures it with CMAKE_PREFIX_PATH):
#   find_package(damperlab 0.1 REQUIRED)
#   target_link_libraries(consumer PRIVATE damperlab::damperlab)
cmake_minimum_required(VERSION 3.18)
project(damperlab_consumer LANGUAGES C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
find_package(damperlab 0.1 REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE damperlab::damperlab m)
target_compile_options(consumer PRIVATE -Wall -Wextra -pedantic)
