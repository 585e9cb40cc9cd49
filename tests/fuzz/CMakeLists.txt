# libFuzzer targets (HEAVEKIT_FUZZ=ON, clang): each is built with -fsanitize=fuzzer and, like
# everything in a fuzz build, with AddressSanitizer and UBSan (see the top CMakeLists.txt).
# Run them with `make fuzz` (scripts/run-fuzz.sh); seed corpora in tests/fuzz/corpus/<target>/.
foreach(target fuzz_sweep_config fuzz_csv fuzz_coefficients fuzz_runtime)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE heavekit_design)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_all DEPENDS fuzz_sweep_config fuzz_csv fuzz_coefficients fuzz_runtime)
