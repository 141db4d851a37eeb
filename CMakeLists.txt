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
option(SWARMFORM_FUZZ "Build the libFuzzer targets (clang; make fuzz, docs/reliability.md)" OFF)

add_compile_options(-Wall -Wextra)
if(SWARMFORM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWARMFORM_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SWARMFORM_SANITIZE)
  # -O1 as AddressSanitizer's documentation advises: at -O0 the suite runs about 40 times
  # slower than Release (hours on two cores); a Debug build keeps NDEBUG unset, so every
  # debug-only invariant check is still on (docs/reliability.md).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# MPI (Debian's OpenMPI): on when found; without it every command runs as one process
# (docs/cluster.md). Only src/support/work_pool.cpp uses it.
option(SWARMFORM_MPI "Build with MPI when it is found (mpirun -np K swarmform ...)" ON)
if(SWARMFORM_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# One static library per module (a folder of src/), linking exactly the modules its row of
# the layer table in docs/architecture.md allows (scripts/check-layers.py checks both).
function(swarmform_module library folder)
  cmake_parse_arguments(MODULE "" "" "DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${folder}/*.cpp)
  add_library(${library} STATIC ${sources})
  target_include_directories(${library} PUBLIC ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${library} PUBLIC ${MODULE_DEPENDS} fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)
endfunction()

swarmform_module(swarmform_support support)
target_compile_definitions(swarmform_support PUBLIC SWARMFORM_VERSION="${PROJECT_VERSION}")
if(SWARMFORM_MPI AND MPI_CXX_FOUND)
  target_link_libraries(swarmform_support PRIVATE MPI::MPI_CXX)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/src/support/work_pool.cpp PROPERTIES COMPILE_DEFINITIONS SWARMFORM_MPI)
  message(STATUS "swarmform: MPI build (mpirun: ${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "swarmform: no MPI (install libopenmpi-dev for mpirun; docs/cluster.md)")
endif()
swarmform_module(swarmform_core core DEPENDS swarmform_support)
swarmform_module(swarmform_rules rules DEPENDS swarmform_support swarmform_core)
swarmform_module(swarmform_proof proof DEPENDS swarmform_support swarmform_core swarmform_rules)
swarmform_module(swarmform_unique unique DEPENDS swarmform_support swarmform_core swarmform_rules)
swarmform_module(swarmform_global global DEPENDS swarmform_support swarmform_core swarmform_rules)
swarmform_module(swarmform_sim_runner sim/runner DEPENDS swarmform_support swarmform_core swarmform_rules)
swarmform_module(swarmform_sim_grid sim/grid
                 DEPENDS swarmform_support swarmform_core swarmform_rules swarmform_sim_runner)
swarmform_module(swarmform_sim_continuous sim/continuous
                 DEPENDS swarmform_support swarmform_core swarmform_rules swarmform_sim_runner)
swarmform_module(swarmform_paper paper DEPENDS swarmform_support swarmform_core)
swarmform_module(swarmform_optimise optimise
                 DEPENDS swarmform_support swarmform_core swarmform_rules swarmform_proof swarmform_global
                         swarmform_sim_runner swarmform_sim_grid)
swarmform_module(swarmform_report report
                 DEPENDS swarmform_support swarmform_core swarmform_rules swarmform_proof swarmform_unique
                         swarmform_global swarmform_sim_runner swarmform_sim_grid swarmform_sim_continuous
                         swarmform_paper)

# Every library, for tests and benchmarks (outside the layers).
add_library(swarmform_lib INTERFACE)
target_link_libraries(swarmform_lib INTERFACE
  swarmform_support swarmform_core swarmform_rules swarmform_proof swarmform_unique swarmform_global
  swarmform_sim_runner swarmform_sim_grid swarmform_sim_continuous swarmform_paper swarmform_report swarmform_optimise)

# The thin CLI: one file per subcommand.
file(GLOB SWARMFORM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(swarmform ${SWARMFORM_CLI_SOURCES})
target_link_libraries(swarmform PRIVATE
  swarmform_support swarmform_core swarmform_rules swarmform_proof swarmform_unique swarmform_global
  swarmform_sim_runner swarmform_sim_grid swarmform_sim_continuous swarmform_paper swarmform_report swarmform_optimise
  CLI11::CLI11)
# Bundled patterns are found next to the binary, not through a path compiled in: an
# installed binary looks in ../share/swarmform/patterns, a build-tree binary in the link
# ${CMAKE_BINARY_DIR}/patterns made here; SWARMFORM_PATTERNS overrides both.
include(GNUInstallDirs)
file(RELATIVE_PATH SWARMFORM_PATTERNS_FROM_BINARY ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/swarmform/patterns)
target_compile_definitions(swarmform PRIVATE SWARMFORM_PATTERNS_FROM_BINARY="${SWARMFORM_PATTERNS_FROM_BINARY}")
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/patterns ${CMAKE_BINARY_DIR}/patterns SYMBOLIC)
install(TARGETS swarmform RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/patterns/ DESTINATION ${CMAKE_INSTALL_DATADIR}/swarmform/patterns
        FILES_MATCHING PATTERN "*.txt")

if(SWARMFORM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The layer order of docs/architecture.md, and proof that its check can fail.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layers COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/check-layers.py --root ${CMAKE_SOURCE_DIR})
  # `cmake --install` to a fresh prefix; the installed binary finds a bundled pattern by name
  # from another working directory, and SWARMFORM_PATTERNS overrides where it looks.
  add_test(NAME install
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${CMAKE_BINARY_DIR}/install-test
                   -P ${CMAKE_SOURCE_DIR}/tests/install_test.cmake)
  add_test(NAME layers.self_test
           COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/check-layers.py --self-test --root ${CMAKE_SOURCE_DIR})
  # The repository stands alone (no citation outside it, no issue numbers), includes in the
  # house order, and proof that both checks can fail.
  foreach(check standalone includes)
    add_test(NAME ${check} COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/check-sources.py ${check} --root ${CMAKE_SOURCE_DIR})
  endforeach()
  add_test(NAME sources.self_test
           COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/scripts/check-sources.py --self-test --root ${CMAKE_SOURCE_DIR})
endif()
add_subdirectory(fuzz)
if(SWARMFORM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
