# Facial modelling and puppetry benchmarks; numbers and the command in docs/performance.md ("Facial modelling", "Puppetry").
faceover_executable(bench_model SOURCES model_bench.cpp puppet_bench.cpp LIBS faceover::model faceover::puppet benchmark::benchmark)
