# Animation chain per-tick costs: whole tick, and each stage. Numbers and the command in
# docs/performance.md ("Animation chain").
faceover_executable(bench_anim SOURCES anim_bench.cpp LIBS faceover::anim benchmark::benchmark)
