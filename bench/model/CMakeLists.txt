# Facial modelling benchmarks (docs/performance/model.md).
faceover_executable(faceover_model_bench SOURCES model_bench.cpp LIBS faceover::model benchmark::benchmark)
