# Glove2UAV operator console: top-level build.
cmake_minimum_required(VERSION 3.25)
project(glove2uav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(G2U_BUILD_TESTS "Build the tests" ON)
option(G2U_BUILD_BENCH "Build the benchmarks" ON)
option(G2U_WITH_ROS "The ROS 1 link and --ros-publish, when roscpp is installed (docs/ros.md)" ON)
# The sanitizer build (scripts/fuzz, and scripts/test's second build directory): clang, every target
# with ASan + UBSan (a UB report aborts) and libFuzzer's coverage instrumentation, so the fuzz targets
# of tests/fuzz see the edges of the libraries they call and the unit tests run under the sanitizers.
option(G2U_SANITIZE "Build with ASan + UBSan (clang) and the libFuzzer targets (tests/fuzz)" OFF)
if(G2U_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "G2U_SANITIZE=ON needs clang (scripts/fuzz configures with clang++-14)")
  endif()
  set(G2U_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${G2U_SANITIZER_FLAGS} -fsanitize=fuzzer-no-link)
  add_link_options(${G2U_SANITIZER_FLAGS})
endif()

# Warnings for our own targets only (dependencies come in as SYSTEM includes).
add_library(g2u_warnings INTERFACE)
target_compile_options(g2u_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       -Wconversion -Wno-sign-conversion)

# Dependencies: all from Debian packages (scripts/setup installs them).
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(simdjson REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(websocketpp CONFIG REQUIRED)  # no version: its version file demands an exact match
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# libsodium: HMAC-SHA256 of glove frames, SHA-256 of MAVLink signatures, key generation (docs/security.md).
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# Standalone Asio has no CMake config: an interface target with its define.
add_library(g2u_asio INTERFACE)
target_compile_definitions(g2u_asio INTERFACE ASIO_STANDALONE)
target_link_libraries(g2u_asio INTERFACE Threads::Threads)

set(G2U_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "The steering folder with the BROAD trials (tests skip where it is absent)")

add_subdirectory(firmware/core)
if(EXISTS ${CMAKE_SOURCE_DIR}/web/CMakeLists.txt)
  add_subdirectory(web)  # the dashboard bundle, embedded as g2u_web_assets
endif()
add_subdirectory(server)

if(G2U_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
