# Tests of the volume acquisition (baker/acquire/volume): doctest programs.
# test_canny and test_scan_synthetic draw pictures through the preview library.
foreach(name volume_io volume_hostile tissue_hu canny registration scan_synthetic phantom_scan orient_volume
             scan_threads)
  add_executable(test_acquire_${name} test_${name}.cpp)
  target_link_libraries(test_acquire_${name} PRIVATE mimik_acquire_volume doctest::doctest)
  target_compile_options(test_acquire_${name} PRIVATE ${MIMIK_CXX_WARNINGS})
  target_compile_definitions(test_acquire_${name} PRIVATE
    MIMIK_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp_${name}")
  add_test(NAME acquire.${name} COMMAND test_acquire_${name})
endforeach()
target_link_libraries(test_acquire_canny PRIVATE mimik_preview)
target_compile_definitions(test_acquire_volume_hostile PRIVATE MIMIK_VOLUME_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
target_link_libraries(test_acquire_scan_synthetic PRIVATE mimik_preview)

# A tool: writes preview PNGs of a volume head and its range scan.
add_executable(mimik_volume_preview volume_preview_main.cpp)
target_link_libraries(mimik_volume_preview PRIVATE mimik_acquire_volume mimik_preview)
target_compile_options(mimik_volume_preview PRIVATE ${MIMIK_CXX_WARNINGS})

# The shared range-image cleanup and the measurement behind its constants
# (the phantom's CT; the james scan when the shared data exist).
add_executable(test_acquire_range_cleanup test_range_cleanup.cpp)
target_link_libraries(test_acquire_range_cleanup PRIVATE mimik_acquire_volume mimik_acquire_scan doctest::doctest)
target_compile_options(test_acquire_range_cleanup PRIVATE ${MIMIK_CXX_WARNINGS})
target_compile_definitions(test_acquire_range_cleanup PRIVATE MIMIK_SHARED_DATA_DIR="${MIMIK_SHARED_DATA_DIR}")
add_test(NAME acquire.range_cleanup COMMAND test_acquire_range_cleanup)

# The libFuzzer harness of the volume readers: scripts/fuzz.sh builds it with clang
# (MIMIK_FUZZ); every build links it with a replay main too, and ctest
# runs that on the committed corpus (seeds and past findings).
find_package(GDCM REQUIRED)  # the harness turns GDCM's warnings off
add_executable(replay-fuzz-volume fuzz/fuzz_volume_readers.cpp ${PROJECT_SOURCE_DIR}/tests/core/fuzz/replay_main.cpp)
target_link_libraries(replay-fuzz-volume PRIVATE mimik_acquire_volume gdcmCommon)
add_test(NAME acquire.fuzz_corpus COMMAND replay-fuzz-volume ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus)
if(MIMIK_FUZZ)
  add_executable(mimik-fuzz-volume fuzz/fuzz_volume_readers.cpp)
  target_link_libraries(mimik-fuzz-volume PRIVATE mimik_acquire_volume gdcmCommon)
  target_link_options(mimik-fuzz-volume PRIVATE -fsanitize=fuzzer)
endif()

# A real clinical CT (Debian's invesalius-examples) converted and baked end to end.
add_test(NAME acquire.clinical_ct
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/clinical_ct.sh $<TARGET_FILE:mimik-bake> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/clinical_ct)
set_tests_properties(acquire.clinical_ct PROPERTIES SKIP_RETURN_CODE 77)
