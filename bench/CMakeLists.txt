# Benchmarks (Google Benchmark). Speed is measured here, never in a test.
add_executable(nbv_bench_render render_bench.cc)
target_link_libraries(nbv_bench_render PRIVATE nbv_sim benchmark::benchmark)
target_compile_definitions(nbv_bench_render PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nbv_set_warnings(nbv_bench_render)
