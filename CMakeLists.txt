cmake_minimum_required(VERSION 3.25)
# -O2, not -O3 and not -march=native: GCC 12.2 miscompiles Eigen::Quaternionf::normalize() in loops
# with AVX-512 on the CI CPU, and the shipped flags are the ones the tests run under. Set in the
# cache before project() fills it, so -DCMAKE_CXX_FLAGS_RELEASE=... still overrides it.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags of a Release build (C++)")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags of a Release build (C)")
project(imutrack VERSION 0.2.0 LANGUAGES CXX)
if(CMAKE_CXX_FLAGS_RELEASE MATCHES "-O3")
  message(WARNING "CMAKE_CXX_FLAGS_RELEASE is \"${CMAKE_CXX_FLAGS_RELEASE}\": GCC 12.2 miscompiles "
                  "Eigen at -O3 with AVX-512 and the tests run at -O2 (a build folder whose cache "
                  "holds CMake's default: -DCMAKE_CXX_FLAGS_RELEASE=\"-O2 -DNDEBUG\")")
endif()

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
# Only the Eigen-only tracker (no logs, devices, Ceres, daemon, command line, tests or benchmarks):
# for a project that wants the filter and nothing else.
option(IMUTRACK_TRACKER_ONLY "Build and install only imutrack::tracker" OFF)
option(IMUTRACK_BUILD_TESTS "Build the GoogleTest suite" ON)
# The optional features, each with what it needs; off, its commands, flags and tests are left out
# and `imutrack --help` says so. The core (tracker, logs, drivers, replay, daemon, the command
# line) needs Eigen, zlib, libserialport, CLI11, toml++, spdlog and nlohmann-json.
option(IMUTRACK_CALIBRATION "The calibration fits, with Ceres: imutrack calibrate bias|multipos|mag"
       ON)
option(IMUTRACK_WEB "The live 3D view in a browser, with cpp-httplib and libjs-three: --http" ON)
option(IMUTRACK_MQTT "Publishing to an MQTT broker, with libmosquitto: run --mqtt" ON)
option(IMUTRACK_SYSTEMD "Readiness, watchdog and socket activation under systemd, with libsystemd"
       ON)
option(IMUTRACK_BAG_COMPRESSION
       "Compressed chunks of ROS bags and MCAP files: libzstd, liblz4, libxxhash, libbz2" ON)
option(IMUTRACK_PYTHON "The Python module, with pybind11 (needs IMUTRACK_CALIBRATION)" ON)
# The benchmarks are for the developers: built when Google Benchmark is there.
find_package(benchmark QUIET)
option(IMUTRACK_BENCHMARKS "The Google Benchmark programs of bench/" ${benchmark_FOUND})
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
if(IMUTRACK_SYSTEMD)
  pkg_check_modules(libsystemd REQUIRED IMPORTED_TARGET libsystemd)
endif()
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
if(IMUTRACK_CALIBRATION)
  find_package(Ceres 2.1 REQUIRED)
endif()
if(IMUTRACK_PYTHON AND NOT IMUTRACK_CALIBRATION)
  message(FATAL_ERROR "IMUTRACK_PYTHON needs IMUTRACK_CALIBRATION (the module has the fits): "
                      "-DIMUTRACK_PYTHON=OFF, or IMUTRACK_CALIBRATION=ON")
endif()
# What the code is told of the features (the command line, the tests).
add_library(imutrack_features INTERFACE)
foreach(feature CALIBRATION WEB MQTT SYSTEMD BAG_COMPRESSION)
  if(IMUTRACK_${feature})
    target_compile_definitions(imutrack_features INTERFACE IMUTRACK_WITH_${feature}=1)
  else()
    target_compile_definitions(imutrack_features INTERFACE IMUTRACK_WITH_${feature}=0)
  endif()
endforeach()

add_subdirectory(logs)
add_subdirectory(bags)
add_subdirectory(drivers)
add_subdirectory(calibration)
add_subdirectory(replay)
add_subdirectory(daemon)
if(IMUTRACK_WEB)
  add_subdirectory(web)
endif()
if(IMUTRACK_MQTT)
  add_subdirectory(mqtt)
endif()
add_subdirectory(apps/imutrack)
include(cmake/install.cmake)

if(IMUTRACK_BUILD_TESTS OR IMUTRACK_BENCHMARKS)
  add_subdirectory(tests/support)
endif()
if(IMUTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IMUTRACK_PYTHON)
  add_subdirectory(python)
endif()
if(IMUTRACK_BENCHMARKS)
  add_subdirectory(bench)
endif()
include(cmake/package.cmake)
if(IMUTRACK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
