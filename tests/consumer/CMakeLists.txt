# A project of a valvesim user, built against the installed package (tests/consumer/
# install_test.sh installs valvesim into a temporary prefix and builds this with it).
cmake_minimum_required(VERSION 3.25)
project(valvesim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(valvesim 0.1 REQUIRED)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE valvesim::sim valvesim::scenarios)
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
# Where the installed scenarios and demonstrations are.
target_compile_definitions(consumer PRIVATE VALVESIM_DATA_DIR="${VALVESIM_DATA_DIR}")
