cmake_minimum_required(VERSION 3.22)
project(rhizo VERSION 0.7.0 LANGUAGES CXX)

option(RHIZO_BUILD_SERVICE "Build the gRPC server, the CLI and their tests (needs gRPC, Protobuf, SQLite)" ON)
option(RHIZO_BUILD_TESTS "Build the test suite" ON)
option(RHIZO_BUILD_BENCH "Build the benchmarks" ON)
option(RHIZO_TSAN "Build the service's gRPC-free job, bus and store tests with ThreadSanitizer" OFF)
option(RHIZO_PCH "Precompile the third-party headers of the service, CLI and service tests" ON)
option(RHIZO_UNITY "Compile the service, CLI and service tests in batches of sources (unity build)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Results must be bitwise reproducible for one build: no -ffast-math, no -march=native, and no
# FMA contraction (GCC contracts a*b+c across statements otherwise when the target has FMA).
add_compile_options(-ffp-contract=off)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)

set(RHIZO_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
# rhizo_precompile(target <header>...): the service's sources spend most of their compile time
# parsing gRPC's, protobuf's and GoogleTest's headers (one end-to-end test file: 14.4 s → 11.0 s
# user with them precompiled). The core's are dominated by optimising its own templates, where a
# precompiled header gained nothing (measured), so the core targets have none.
set(RHIZO_PCH_SERVICE <grpcpp/grpcpp.h> <google/protobuf/util/json_util.h>
    <rhizo/v1/service.grpc.pb.h>)
function(rhizo_precompile target)
    if(RHIZO_PCH AND NOT RHIZO_TSAN)
        target_precompile_headers(${target} PRIVATE ${ARGN})
    endif()
endfunction()
# rhizo_unity(target): compile the target's sources eight at a time, one translation unit per
# batch, so gRPC's and protobuf's templates are instantiated once per batch instead of once per
# file (CI builds from scratch on 2 cores; RHIZO_UNITY=OFF for edit-compile work on one file).
# The core is not batched: its sources' file-local names (kFormat, …) collide when joined.
function(rhizo_unity target)
    if(RHIZO_UNITY)
        set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    endif()
endfunction()
if(RHIZO_TSAN)
    # Only the gRPC- and TBB-free service tests are meant for this build (tests/service/tsan).
    add_compile_options(-fsanitize=thread -g -O1)
    add_link_options(-fsanitize=thread)
endif()

add_subdirectory(core)

if(RHIZO_BUILD_TESTS)
    enable_testing()
    find_package(GTest CONFIG REQUIRED)
    include(GoogleTest)
endif()
if(RHIZO_BUILD_SERVICE)
    # The service: proto/ (API), server/ (rhizod and its libraries), client/ (the rhizo CLI).
    find_package(Protobuf REQUIRED)
    find_package(gRPC CONFIG REQUIRED)
    find_package(SQLite3 REQUIRED)
    find_package(CLI11 CONFIG REQUIRED)
    find_package(nlohmann_json 3 CONFIG REQUIRED)
    set(RHIZO_MODEL_VERSION "rhizo-${PROJECT_VERSION}")
    if(NOT RHIZO_TSAN)
        add_subdirectory(proto)
    endif()
    add_subdirectory(server)
endif()
add_subdirectory(client)
add_subdirectory(tests)
