find_package(benchmark REQUIRED)
add_executable(dembreak_microbench micro_benchmarks.cpp)
target_link_libraries(dembreak_microbench PRIVATE dembreak_lib benchmark::benchmark)
target_compile_options(dembreak_microbench PRIVATE ${DEMBREAK_WARNINGS})
