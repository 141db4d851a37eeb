# Fuzz targets of every input parser (docs/reliability.md). Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput and has a saved corpus in corpus/<name>/.
#  - Every build: fuzz_replay_<name> runs the target on its saved corpus without libFuzzer,
#    as the ctest fuzz.<name> (so `make test` replays every corpus).
#  - SWARMFORM_FUZZ=ON (clang only; `make fuzz`): fuzz_<name> is the libFuzzer binary, and the
#    libraries it links are built with coverage, AddressSanitizer and UBSan.
set(SWARMFORM_FUZZ_TARGETS pattern rule_table sim_config manifest trace trials_csv)
set(SWARMFORM_FUZZ_LIBRARIES swarmform_support swarmform_core swarmform_rules swarmform_sim_runner
                             swarmform_sim_grid swarmform_sim_continuous)

if(SWARMFORM_FUZZ)
  add_custom_target(fuzz_targets)
endif()
foreach(target ${SWARMFORM_FUZZ_TARGETS})
  if(SWARMFORM_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_include_directories(fuzz_${target} PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(fuzz_${target} PRIVATE ${SWARMFORM_FUZZ_LIBRARIES})
    add_dependencies(fuzz_targets fuzz_${target})
  endif()
  if(SWARMFORM_BUILD_TESTS)
    add_executable(fuzz_replay_${target} fuzz_${target}.cpp replay_main.cpp)
    target_include_directories(fuzz_replay_${target} PRIVATE ${CMAKE_SOURCE_DIR})
    target_link_libraries(fuzz_replay_${target} PRIVATE ${SWARMFORM_FUZZ_LIBRARIES})
    add_test(NAME fuzz.${target} COMMAND fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endif()
endforeach()
