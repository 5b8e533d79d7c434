cmake_minimum_required(VERSION 3.22)
project(rockcal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ROCKCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROCKCAL_WERROR "Treat warnings as errors" ON)
option(ROCKCAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ROCKCAL_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)

# Determinism: no fused multiply-add contraction, so results do not depend on what the compiler
# chose to fuse (see tests/determinism_test.cpp).
add_compile_options(-ffp-contract=off -Wall -Wextra -Wpedantic)
if(ROCKCAL_WERROR)
  add_compile_options(-Werror)
endif()
if(ROCKCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# Code version recorded with every run.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE ROCKCAL_GIT
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ROCKCAL_GIT)
  set(ROCKCAL_GIT "unknown")
endif()

add_subdirectory(solver)
add_subdirectory(regress)
add_subdirectory(db)
add_subdirectory(calibrate)
add_subdirectory(cli)
if(ROCKCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROCKCAL_BUILD_BENCHMARKS AND NOT ROCKCAL_SANITIZE)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
