cmake_minimum_required(VERSION 3.22)
project(vigo_bench VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the benchmark is the product, and it must be fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VIGO_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VIGO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VIGO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# The libFuzzer targets (tests/fuzz), alone in their own build directory: clang only, every
# library under AddressSanitizer + UndefinedBehaviorSanitizer, no app, tests or benchmarks.
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DVIGO_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
option(VIGO_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)

if(VIGO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(VIGO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VIGO_FUZZ=ON needs clang (CC=clang CXX=clang++ in a separate build directory such as "
                        "build-fuzz); tools/bootstrap.sh installs clang and libfuzzer-14-dev")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(mujoco 2.2 REQUIRED CONFIG)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LBFGS REQUIRED IMPORTED_TARGET liblbfgs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings on and clean for all of our own code.
add_library(vigo_warnings INTERFACE)
target_compile_options(vigo_warnings INTERFACE -Wall -Wextra)

# Code version recorded with every benchmark experiment: project version + git commit
# (+dirty), regenerated at every build so that it never goes stale.
set(VIGO_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(vigo_code_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${VIGO_GENERATED_DIR}/vigo_code_version.h -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/code_version.cmake
  BYPRODUCTS ${VIGO_GENERATED_DIR}/vigo_code_version.h
  COMMENT "code version")

# Where the shipped data lives, so that tests and the CLI find scenarios/ and configs/.
set(VIGO_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# The library, one folder per pipeline stage, in dependency order.
add_subdirectory(src/core)
add_subdirectory(src/sim)
add_subdirectory(src/sensors)
add_subdirectory(src/perception)
add_subdirectory(src/planning)
add_subdirectory(src/results)
add_subdirectory(src/runner)
if(VIGO_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(src/viz)
add_subdirectory(src/app)

if(VIGO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VIGO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/benchmarks)
endif()
