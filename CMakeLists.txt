cmake_minimum_required(VERSION 3.20)
project(swarmform VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(SWARMFORM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SWARMFORM_BUILD_TESTS "Build the tests" ON)
option(SWARMFORM_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra)
if(SWARMFORM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The library: one folder per concept under src/, everything but the CLI.
file(GLOB_RECURSE SWARMFORM_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER SWARMFORM_LIB_SOURCES EXCLUDE REGEX "/src/cli/")
add_library(swarmform_lib STATIC ${SWARMFORM_LIB_SOURCES})
set_target_properties(swarmform_lib PROPERTIES OUTPUT_NAME swarmform)
target_include_directories(swarmform_lib PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(swarmform_lib PUBLIC fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(swarmform_lib PUBLIC SWARMFORM_VERSION="${PROJECT_VERSION}")

# The thin CLI: one file per subcommand.
file(GLOB SWARMFORM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(swarmform ${SWARMFORM_CLI_SOURCES})
target_link_libraries(swarmform PRIVATE swarmform_lib CLI11::CLI11)
target_compile_definitions(swarmform PRIVATE SWARMFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(SWARMFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWARMFORM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
