cmake_minimum_required(VERSION 3.22)
# C is required: ITK's configuration probes HDF5 with a C compiler.
project(RenderVox VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(RVX_BUILD_GUI "Build the Qt application" ON)
option(RVX_BUILD_TESTS "Build the tests" ON)
option(RVX_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# Sanitizer builds (a second build tree; docs/robustness.md). RVX_SANITIZE: "address,undefined"
# or "thread". RVX_FUZZ (clang): libFuzzer harnesses with ASan+UBSan coverage everywhere.
set(RVX_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread")
option(RVX_FUZZ "Build the libFuzzer harnesses (clang)" OFF)

find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra)
if(RVX_FUZZ)
  set(RVX_SANITIZE "address,undefined")
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(RVX_SANITIZE)
  # -g1: line tables for the reports' stacks, small objects; the prefix map keeps ccache hits
  # across checkouts (ccache hashes the working folder of -g builds otherwise).
  add_compile_options(-fsanitize=${RVX_SANITIZE} -fno-omit-frame-pointer -g1 -fdebug-prefix-map=${PROJECT_SOURCE_DIR}=.)
  add_link_options(-fsanitize=${RVX_SANITIZE})
  if(RVX_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
endif()

add_subdirectory(libs)
add_subdirectory(io)
if(RVX_BUILD_GUI)
  add_subdirectory(gui)
endif()
add_subdirectory(apps)
if(RVX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(packaging)
