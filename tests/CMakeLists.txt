find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SWARMFORM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(swarmform_tests ${SWARMFORM_TEST_SOURCES})
target_link_libraries(swarmform_tests PRIVATE swarmform_lib GTest::gtest GTest::gtest_main)
# CLI tests run the real binary on the bundled patterns.
target_compile_definitions(swarmform_tests PRIVATE
  SWARMFORM_BIN="$<TARGET_FILE:swarmform>"
  SWARMFORM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(swarmform_tests swarmform)
gtest_discover_tests(swarmform_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Browser tests of the report and view pages (web/tests/*.test.mjs): node drives Debian's
# headless chromium through playwright-core. scripts/install-deps.sh installs chromium, node
# and web/node_modules; a missing piece makes these tests fail with the reason (no silent skip).
find_program(SWARMFORM_NODE node)
file(GLOB SWARMFORM_WEB_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/tests/*.test.mjs)
set(SWARMFORM_WEB_TMP ${CMAKE_CURRENT_BINARY_DIR}/web-tmp)
file(MAKE_DIRECTORY ${SWARMFORM_WEB_TMP})
foreach(web_test ${SWARMFORM_WEB_TESTS})
  get_filename_component(web_name ${web_test} NAME_WE)
  if(SWARMFORM_NODE)
    add_test(NAME web.${web_name}
             COMMAND ${SWARMFORM_NODE} ${web_test} $<TARGET_FILE:swarmform> ${SWARMFORM_WEB_TMP}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  else()
    add_test(NAME web.${web_name}
             COMMAND ${CMAKE_COMMAND} -E echo "node not found: run scripts/install-deps.sh")
    set_tests_properties(web.${web_name} PROPERTIES WILL_FAIL TRUE)
  endif()
  set_tests_properties(web.${web_name} PROPERTIES TIMEOUT 300 LABELS browser)
endforeach()

# Shards, merge and MPI runs (docs/cluster.md). The MPI cases get mpirun when swarmform was
# built with MPI and are skipped (exit 77, with the reason) only without it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(SWARMFORM_MPI AND MPI_CXX_FOUND)
  set(SWARMFORM_MPIRUN ${MPIEXEC_EXECUTABLE})
else()
  set(SWARMFORM_MPIRUN "")
endif()
if(SWARMFORM_MPIRUN)
  # Back-to-back run_tasks calls with a slow rank (support/work_pool.cpp, docs/cluster.md).
  add_executable(work_pool_mpi mpi/work_pool_mpi.cpp)
  target_link_libraries(work_pool_mpi PRIVATE swarmform_support)
  add_test(NAME cluster.work-pool-back-to-back
           COMMAND ${SWARMFORM_MPIRUN} -np 3 --oversubscribe --allow-run-as-root --mca btl self,vader
                   $<TARGET_FILE:work_pool_mpi>)
  set_tests_properties(cluster.work-pool-back-to-back PROPERTIES TIMEOUT 120)
endif()
foreach(cluster_case shard-grid shard-sim shard-unique merge-refusals mpi-same mpi-kill unique-kill optimise-shard optimise-mpi)
  add_test(NAME cluster.${cluster_case}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cluster_test.py $<TARGET_FILE:swarmform>
                   ${cluster_case} "${SWARMFORM_MPIRUN}")
  set_tests_properties(cluster.${cluster_case} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()
# Under the sanitizers (make asan, docs/reliability.md): OpenMPI does not free what MPI_Init and
# its plugins allocate (the plugins are unloaded, so their frames have no name to suppress), so
# LeakSanitizer is off for the tests that run mpirun; AddressSanitizer and UBSan stay on.
if(SWARMFORM_SANITIZE AND SWARMFORM_MPIRUN)
  set_tests_properties(cluster.work-pool-back-to-back cluster.mpi-same cluster.mpi-kill cluster.unique-kill
                       cluster.optimise-mpi PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

# scripts/bench-against.py (the side-by-side speed table of docs/benchmarks.md) on fake programs.
add_test(NAME scripts.bench-against
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/bench_against_test.py ${CMAKE_SOURCE_DIR}/scripts/bench-against.py)
set_tests_properties(scripts.bench-against PROPERTIES TIMEOUT 60)
