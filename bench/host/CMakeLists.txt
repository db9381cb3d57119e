# Host per-frame costs at 1080p: composite, OCIO (plate in, display out), EXR write,
# sidecar append, and the whole host side of one tick. docs/performance/host.md.
add_executable(bench_host host_bench.cpp)
target_link_libraries(bench_host PRIVATE faceover_build_flags faceover::host faceover::colour benchmark::benchmark)
