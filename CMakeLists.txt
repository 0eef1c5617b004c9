cmake_minimum_required(VERSION 3.25)
project(scanmend VERSION 0.1.0 DESCRIPTION "Context-based repair of shape and appearance in 3D scans"
        LANGUAGES CXX)

# Tests, benchmarks and install rules default to on only when scanmend is the top-level project,
# as fmt does with FMT_MASTER_PROJECT, so that add_subdirectory(scanmend) stays quiet.
set(SCANMEND_MASTER_PROJECT OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(SCANMEND_MASTER_PROJECT ON)
endif()

option(SCANMEND_BUILD_TESTS "Build the GoogleTest suite" ${SCANMEND_MASTER_PROJECT})
option(SCANMEND_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ${SCANMEND_MASTER_PROJECT})
option(SCANMEND_BUILD_APPS "Build the scanmend command-line tool" ON)
option(SCANMEND_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(SCANMEND_INSTALL "Generate install rules" ${SCANMEND_MASTER_PROJECT})
set(SCANMEND_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
set(SCANMEND_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Default folder of the real scans used by tests and benchmarks (overridden by $SCANMEND_DATA)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(SCANMEND_SANITIZE)
  add_compile_options(-fsanitize=${SCANMEND_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SCANMEND_SANITIZE})
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(src)

if(SCANMEND_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/scanmend)
endif()

if(SCANMEND_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(SCANMEND_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(SCANMEND_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(SCANMEND_INSTALL)
  include(cmake/install.cmake)
endif()
