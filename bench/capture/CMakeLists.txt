# Capture benchmarks: pixel conversion and hand-off cost per frame at 720p/1080p, and the
# GigE receive rate from Aravis' fake camera at its maximum size. Numbers and the command
# in docs/performance.md ("Capture").
faceover_executable(bench_capture SOURCES capture_bench.cpp
  LIBS faceover::capture opencv_imgproc PkgConfig::ARAVIS benchmark::benchmark Threads::Threads)
target_include_directories(bench_capture PRIVATE ${PROJECT_SOURCE_DIR}/tests/tracker/capture ${PROJECT_SOURCE_DIR}/tracker/capture/src)
