cmake_minimum_required(VERSION 3.22)
project(delta_timejerk VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(CTest)

option(DELTA_WITH_DDS "Build the DDS contracts, services and integration tests" ON)
option(DELTA_WITH_PAGMO "Build the pagmo2 peer-algorithm adapter when pagmo is found" ON)
option(DELTA_WITH_BENCH "Build the Google Benchmark programs under tests/bench" ON)
option(DELTA_FUZZ "Build only the libFuzzer harnesses of tests/fuzz, with clang and sanitizers" OFF)

# Warnings as an interface target (CONTRIBUTING.md, "Build").
add_library(delta_warnings INTERFACE)
add_library(delta::warnings ALIAS delta_warnings)
target_compile_options(delta_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

if(DELTA_FUZZ)  # tests/fuzz/run.sh: every object instrumented for libFuzzer, ASan and UBSan
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DELTA_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(common)
if(DELTA_WITH_DDS)
  add_subdirectory(idl)
  add_subdirectory(client)
endif()
add_subdirectory(services)
if(DELTA_WITH_DDS)
  add_subdirectory(examples)
endif()
if(DELTA_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(BUILD_TESTING)
  add_subdirectory(tests)
endif()
