# Benchmarks: built with the project, never registered as tests (bench/README.md).
add_executable(bench_gas bench_gas.c)
target_link_libraries(bench_gas PRIVATE spam)
