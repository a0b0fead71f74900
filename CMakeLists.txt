cmake_minimum_required(VERSION 3.22)
project(gpeio VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------
# Build options. Release by default; never -march=native (portable binaries,
# and every Eigen user in the process must agree on alignment/SIMD flags).
# ---------------------------------------------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GPEIO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GPEIO_BUILD_SIMULATOR "Build the OSMesa/assimp simulator" ON)
option(GPEIO_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
set(GPEIO_SANITIZE "" CACHE STRING
    "Sanitizers for every target: address, undefined, leak or thread, comma-separated (empty: none)")

# libFuzzer build (tests/README.md, .ci/fuzz.sh): clang only; every target gets coverage
# instrumentation and, unless GPEIO_SANITIZE says otherwise, ASan + UBSan.
if(GPEIO_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GPEIO_BUILD_FUZZERS=ON needs clang (e.g. CC=clang-14 CXX=clang++-14)")
  endif()
  if(NOT GPEIO_SANITIZE)
    set(GPEIO_SANITIZE address,undefined)
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=fuzzer-no-link)
endif()

# Sanitizer build (tests/README.md): every target of the project gets the same flags, so an
# object never mixes instrumented and plain code; tests/CMakeLists.txt sets the run-time options.
if(GPEIO_SANITIZE)
  string(REPLACE "," ";" GPEIO_SANITIZERS "${GPEIO_SANITIZE}")
  foreach(_san ${GPEIO_SANITIZERS})
    if(NOT _san MATCHES "^(address|undefined|leak|thread)$")
      message(FATAL_ERROR "GPEIO_SANITIZE: '${_san}' is not one of address, undefined, leak, thread")
    endif()
  endforeach()
  if("thread" IN_LIST GPEIO_SANITIZERS AND ("address" IN_LIST GPEIO_SANITIZERS OR
                                             "leak" IN_LIST GPEIO_SANITIZERS))
    message(FATAL_ERROR "GPEIO_SANITIZE: thread cannot be combined with address or leak")
  endif()
  # -g1: line tables only, enough for symbolized reports at a fraction of -g's build time.
  add_compile_options(-fsanitize=${GPEIO_SANITIZE} -fno-omit-frame-pointer -g1)
  if(NOT GPEIO_BUILD_FUZZERS)
    # -O1 after the build type's -O3 (the last -O wins): GCC with ASan compiles the Eigen/Ceres
    # sources ~4x faster at -O1 (tests/README.md). The fuzzers keep -O3 for inputs per second.
    add_compile_options(-O1)
  endif()
  add_link_options(-fsanitize=${GPEIO_SANITIZE})
  if("undefined" IN_LIST GPEIO_SANITIZERS)
    # Undefined behaviour aborts the process, so the test fails instead of printing and passing.
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  # Under ASan, Eigen stops assuming glibc's malloc is 16-byte aligned and frees its own
  # blocks differently; Debian's (plain) Ceres keeps the assumption, so both must agree.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# Warnings are per target (gpeio_warnings), not forced on other projects.
add_library(gpeio_warnings INTERFACE)
target_compile_options(gpeio_warnings INTERFACE -Wall -Wextra -Wnon-virtual-dtor)
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_definitions(gpeio_warnings INTERFACE EIGEN_INITIALIZE_MATRICES_BY_NAN)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

# Where the tests find ../shared/data (GPEIO_SHARED_DATA overrides at run time).
set(GPEIO_DEFAULT_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Default location of the shared real-data fixtures")

add_subdirectory(estimator)
if(GPEIO_BUILD_SIMULATOR)
  add_subdirectory(simulator)
endif()
add_subdirectory(tools)
if(GPEIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
