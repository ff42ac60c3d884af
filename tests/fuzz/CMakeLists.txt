# libFuzzer targets for every reader of untrusted files (-DPB_FUZZ=ON, clang). Run them with
# scripts/fuzz.sh (bounded time each, seed corpus in tests/fuzz/corpus/).
foreach(target mesh scenario image csv checkpoint)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_mesh PRIVATE pb_core)
target_link_libraries(fuzz_scenario PRIVATE pb_dem pb_core)
target_link_libraries(fuzz_image PRIVATE pb_imaging pb_core)
target_link_libraries(fuzz_csv PRIVATE pb_core)
target_link_libraries(fuzz_checkpoint PRIVATE pb_dem pb_core)
add_custom_target(fuzz_all DEPENDS fuzz_mesh fuzz_scenario fuzz_image fuzz_csv fuzz_checkpoint)
