# libFuzzer targets (SPH_BUILD_FUZZ=ON with clang; tests/fuzz/run_fuzz.sh runs them). The
# library objects are instrumented by the top-level CMakeLists (fuzzer-no-link, ASan,
# UBSan); the targets link libFuzzer's main.
foreach(target fuzz_scene fuzz_snapshot)
  add_executable(${target} ${target}.c)
  target_link_libraries(${target} PRIVATE sph_static)
  target_compile_options(${target} PRIVATE ${SPH_C_FLAGS} -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The same reader behind a valid seal (forged files: HDF5's parser and the range checks).
add_executable(fuzz_snapshot_sealed fuzz_snapshot.c)
target_compile_definitions(fuzz_snapshot_sealed PRIVATE FUZZ_SEALED=1)
target_link_libraries(fuzz_snapshot_sealed PRIVATE sph_static)
target_compile_options(fuzz_snapshot_sealed PRIVATE ${SPH_C_FLAGS} -fsanitize=fuzzer)
target_link_options(fuzz_snapshot_sealed PRIVATE -fsanitize=fuzzer)
# A short run of each target on its seed corpus (20 s each).
add_test(NAME fuzz.smoke
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh 20 --build-dir ${PROJECT_BINARY_DIR})
set_tests_properties(fuzz.smoke PROPERTIES TIMEOUT 600 LABELS fuzz)
