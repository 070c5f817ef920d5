# Benchmarks (Google Benchmark). Speed is measured here, never in a test.
add_executable(nbv_bench_render render_bench.cc)
target_link_libraries(nbv_bench_render PRIVATE nbv_sim benchmark::benchmark)
target_compile_definitions(nbv_bench_render PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nbv_set_warnings(nbv_bench_render)

add_executable(nbv_bench_ik ik_bench.cc)
target_link_libraries(nbv_bench_ik PRIVATE nbv_motion benchmark::benchmark)
target_compile_definitions(nbv_bench_ik PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nbv_set_warnings(nbv_bench_ik)

add_executable(nbv_bench_map_collision map_collision_bench.cc)
target_link_libraries(nbv_bench_map_collision PRIVATE nbv_motion nbv_mapping benchmark::benchmark)
target_compile_definitions(nbv_bench_map_collision PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nbv_set_warnings(nbv_bench_map_collision)

add_executable(nbv_bench_collision collision_bench.cc)
target_link_libraries(nbv_bench_collision PRIVATE nbv_sim benchmark::benchmark)
target_compile_definitions(nbv_bench_collision PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nbv_set_warnings(nbv_bench_collision)

add_executable(nbv_bench_plan plan_bench.cc)
target_link_libraries(nbv_bench_plan PRIVATE nbv_harness benchmark::benchmark)
target_compile_definitions(nbv_bench_plan PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
nbv_set_warnings(nbv_bench_plan)

add_executable(nbv_bench_gains gains_bench.cc)
target_link_libraries(nbv_bench_gains PRIVATE nbv_planning benchmark::benchmark)
nbv_set_warnings(nbv_bench_gains)
