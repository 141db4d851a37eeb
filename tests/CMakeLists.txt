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
