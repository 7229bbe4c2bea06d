cmake_minimum_required(VERSION 3.25)
# C is enabled because idlc_generate emits C sources for the DDS types.
project(situated VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SITUATED_WERROR "Treat warnings as errors (on in CI)" OFF)
option(SITUATED_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SITUATED_BUILD_TESTS "Build the tests" ON)
option(SITUATED_BUILD_BENCH "Build the benchmarks" ON)
option(SITUATED_FUZZ "Link the fuzz targets with libFuzzer (clang only: the fuzz preset)" OFF)

# Every executable lands in build/<preset>/bin/.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_library(situated_warnings INTERFACE)
target_compile_options(situated_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${SITUATED_WERROR}>:-Werror>
  # GCC 12 reports false -Wrestrict on inlined std::string copies at -O2 (GCC bug 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(SITUATED_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SITUATED_FUZZ)
  # Coverage for libFuzzer everywhere, the sanitizers to turn a bad access into a finding.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CycloneDDS 0.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf 3.21 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

set(SITUATED_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(tools)

if(SITUATED_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SITUATED_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
