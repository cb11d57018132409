# libFuzzer targets (clang): the scenario parser and the checkpoint reader. `make fuzz` builds them
# with AddressSanitizer and UndefinedBehaviorSanitizer and runs each for FUZZ_SECONDS on its seed
# corpus (corpus/scenario: the example and test scenarios; corpus/checkpoint: small checkpoints'
# payloads, the 32-byte header and the 8-byte checksum cut off; `make fuzz` copies both).
foreach(target fuzz_scenario fuzz_checkpoint)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE dembreak_lib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
