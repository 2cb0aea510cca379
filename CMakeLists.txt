cmake_minimum_required(VERSION 3.25)
project(valvesim VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Deterministic batch simulator of learned AUV valve turning")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)

option(VALVESIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(VALVESIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VALVESIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(VALVESIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang; the fuzz preset)" OFF)

# Warnings everywhere; no -ffast-math (it breaks reproducibility).
add_compile_options(-Wall -Wextra -Wpedantic)
if(VALVESIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(VALVESIM_FUZZ)
  # Coverage and sanitizers in every library the fuzz targets link; main comes from libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- Dependencies: all Debian packages (scripts/debian-packages.txt). ---
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
# Bullet in double precision, on purpose: the float build drifts the slow
# hydrodynamic states, and the two must never be mixed (ABI). pkg-config's
# bullet-float64 carries -DBT_USE_DOUBLE_PRECISION with the *-float64 libraries.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(scenarios)
add_subdirectory(sim)
add_subdirectory(vision)
add_subdirectory(app)
include(cmake/install.cmake)

if(VALVESIM_BUILD_TESTS OR VALVESIM_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(VALVESIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VALVESIM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(VALVESIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
