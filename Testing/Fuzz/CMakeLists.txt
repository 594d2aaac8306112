# libFuzzer targets of the readers (RADGATHER_BUILD_FUZZERS, clang; scripts/fuzz.sh builds them
# with RADGATHER_SANITIZE and runs them). The Core gets libFuzzer's coverage instrumentation; the
# seed corpora are corpus/<target>/.
target_compile_options(RadGatherCore PRIVATE -fsanitize=fuzzer-no-link)
foreach(t IN ITEMS obj mgf solution exr)
  string(SUBSTRING ${t} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${t} 1 -1 rest)
  add_executable(fuzz_${t} Fuzz${first}${rest}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE RadGatherCore)
  target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
