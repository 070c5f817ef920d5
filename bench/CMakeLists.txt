# Benchmarks (Google Benchmark). Speed is measured here, never in a test.
nbv_add_benchmark(nbv_bench_render SOURCES render_bench.cc DEPS nbv_sim)
nbv_add_benchmark(nbv_bench_ik SOURCES ik_bench.cc DEPS nbv_motion)
nbv_add_benchmark(nbv_bench_map_collision SOURCES map_collision_bench.cc DEPS nbv_motion nbv_mapping)
nbv_add_benchmark(nbv_bench_collision SOURCES collision_bench.cc DEPS nbv_sim)
nbv_add_benchmark(nbv_bench_plan SOURCES plan_bench.cc DEPS nbv_harness)
nbv_add_benchmark(nbv_bench_stages SOURCES stages_bench.cc DEPS nbv_harness)
nbv_add_benchmark(nbv_bench_gains SOURCES gains_bench.cc DEPS nbv_planning)
nbv_add_benchmark(nbv_bench_completion SOURCES completion_bench.cc DEPS nbv_completion)
