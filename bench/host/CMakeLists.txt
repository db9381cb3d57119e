# Host per-frame costs at 1080p: composite, OCIO (plate in, display out), EXR write,
# sidecar append, and the whole host side of one tick. Numbers and the command in
# docs/performance.md ("Stub host").
faceover_executable(bench_host SOURCES host_bench.cpp LIBS faceover::host faceover::colour benchmark::benchmark)
