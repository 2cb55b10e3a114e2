cmake_minimum_required(VERSION 3.25)
project(imutrack VERSION 0.2.0 LANGUAGES CXX)

# One library per top-level folder, each depending only downwards (docs/README.md has the tour):
#   tracker (Eigen only)  <-  logs (zlib)  <-  drivers (libserialport)  <-  replay, daemon
#                                  ^-- calibration (Ceres)                         ^-- web, mqtt
#   apps/imutrack: the command line over all of them
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries are linked into the Python module (a shared object) too.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2, not -O3 and not -march=native: GCC 12.2 miscompiles Eigen::Quaternionf::normalize() in loops
# with AVX-512 on the CI CPU, and the shipped flags are the ones the tests run under.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

# Only the Eigen-only tracker (no logs, devices, Ceres, daemon, command line, tests or benchmarks):
# for a project that wants the filter and nothing else.
option(IMUTRACK_TRACKER_ONLY "Build and install only imutrack::tracker" OFF)
option(IMUTRACK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(IMUTRACK_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(IMUTRACK_WERROR "Treat warnings as errors" OFF)
option(IMUTRACK_FUZZ "Build the libFuzzer targets (clang only; scripts/fuzz)" OFF)
set(IMUTRACK_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

include(GNUInstallDirs)
set(imutrack_warning_flags -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast)
if(IMUTRACK_WERROR)
  list(APPEND imutrack_warning_flags -Werror)
endif()
# The project's warnings on one of its own targets (not carried to projects that link it).
function(imutrack_set_warnings target)
  target_compile_options(${target} PRIVATE ${imutrack_warning_flags})
endfunction()
# One of imutrack's libraries: imutrack_NAME from the sources given, known as imutrack::NAME here
# and when installed, its headers in NAME/include. (The tracker, which builds on its own from
# another project too, spells this out in tracker/CMakeLists.txt.)
function(imutrack_library name)
  add_library(imutrack_${name} ${ARGN})
  add_library(imutrack::${name} ALIAS imutrack_${name})
  target_include_directories(imutrack_${name} PUBLIC
                             $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(imutrack_${name} PROPERTIES EXPORT_NAME ${name})
  imutrack_set_warnings(imutrack_${name})
endfunction()
# The warnings for tests and benchmarks, which are not installed.
add_library(imutrack_warnings INTERFACE)
target_compile_options(imutrack_warnings INTERFACE ${imutrack_warning_flags})

# imutrack/version.hpp, from project(VERSION): the one place the version is written.
set(IMUTRACK_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${IMUTRACK_GENERATED_INCLUDE_DIR}/imutrack/version.hpp @ONLY)

if(IMUTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IMUTRACK_FUZZ needs clang: CXX=clang++ cmake ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(IMUTRACK_SANITIZE)
  add_compile_options(-fsanitize=${IMUTRACK_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${IMUTRACK_SANITIZE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_subdirectory(tracker)
if(IMUTRACK_TRACKER_ONLY)
  include(cmake/install.cmake)
  return()
endif()

find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(libserialport REQUIRED IMPORTED_TARGET libserialport>=0.1.1)
pkg_check_modules(tomlplusplus REQUIRED IMPORTED_TARGET tomlplusplus>=3)
pkg_check_modules(libsystemd REQUIRED IMPORTED_TARGET libsystemd)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Ceres 2.1 REQUIRED)

add_subdirectory(logs)
add_subdirectory(drivers)
add_subdirectory(calibration)
add_subdirectory(replay)
add_subdirectory(daemon)
add_subdirectory(web)
add_subdirectory(mqtt)
add_subdirectory(apps/imutrack)
include(cmake/install.cmake)

if(IMUTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(python)
if(IMUTRACK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(cmake/package.cmake)
if(IMUTRACK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
