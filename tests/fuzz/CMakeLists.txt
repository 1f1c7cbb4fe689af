# Fuzzing harnesses (libFuzzer entry points LLVMFuzzerTestOneInput), one per reader of user
# input: the scenario reader, the cast-file reader, the restart restore (and, with ROS, the bag
# reader). Seed corpora and crash reproducers live in corpus/NAME/.
#  - with -DSFRSCC_FUZZ=ON (clang): fuzz_NAME, libFuzzer executables, every layer instrumented
#    with ASan+UBSan and coverage (launch_free_scripts/fuzz.sh builds and runs them);
#  - in the regular build with tests: fuzz_replay_NAME, the same harness driven by
#    replay_main.cc over corpus/NAME/, a ctest each, so every reproducer stays a regression test.
set(SFRSCC_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

function(sfrscc_add_fuzz name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  if(SFRSCC_FUZZ)
    add_executable(fuzz_${name} ${F_SOURCES})
    target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  else()
    add_executable(fuzz_replay_${name} ${F_SOURCES} replay_main.cc)
    target_link_libraries(fuzz_replay_${name} PRIVATE ${F_LIBS})
    target_include_directories(fuzz_replay_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/apps)
    target_include_directories(fuzz_replay_${name} SYSTEM PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
    set_target_properties(fuzz_replay_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${SFRSCC_FUZZ_CORPUS}/${name})
    # Under ASan, as in fuzz.sh: a C allocation over 2 GB returns null, as malloc does without a
    # sanitizer, so the reader's refusal of a file whose sizes HDF5 trusts is what is replayed.
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS "io;fuzz" ENVIRONMENT "OMP_WAIT_POLICY=passive"
      ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::allocator_may_return_null=1:max_allocation_size_mb=2048")
  endif()
endfunction()

# FuzzedDataProvider.h (structured inputs) is a standalone header of clang's libFuzzer: copied
# alone for a gcc build, whose include path must not see clang's other headers.
file(GLOB SFRSCC_FUZZED_DATA_PROVIDER /usr/lib/llvm-*/lib/clang/*/include/fuzzer/FuzzedDataProvider.h)
if(SFRSCC_FUZZED_DATA_PROVIDER)
  list(GET SFRSCC_FUZZED_DATA_PROVIDER 0 SFRSCC_FUZZED_DATA_PROVIDER)
  configure_file(${SFRSCC_FUZZED_DATA_PROVIDER} ${CMAKE_CURRENT_BINARY_DIR}/include/fuzzer/FuzzedDataProvider.h COPYONLY)
endif()

sfrscc_add_fuzz(scenario SOURCES fuzz_scenario.cc LIBS sfrscc_io)
sfrscc_add_fuzz(cast_file SOURCES fuzz_cast_file.cc LIBS sfrscc_io hdf5::hdf5)
if(TARGET sfrscc_cast_lib AND (SFRSCC_FUZZ OR SFRSCC_FUZZED_DATA_PROVIDER))
  sfrscc_add_fuzz(restart SOURCES fuzz_restart.cc LIBS sfrscc_cast_lib)
endif()
if(SFRSCC_WITH_ROS AND TARGET sfrscc_bag_state)
  sfrscc_add_fuzz(bag SOURCES fuzz_bag.cc LIBS sfrscc_bag_state ${catkin_LIBRARIES})
  foreach(t fuzz_bag fuzz_replay_bag)
    if(TARGET ${t})
      target_include_directories(${t} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    endif()
  endforeach()
endif()
