faceover_executable(bench_plugin SOURCES baseline_bench.cpp plugin_tick_bench.cpp avatar_bench.cpp
  LIBS faceover::abi faceover_plugin_core benchmark::benchmark ${CMAKE_DL_LIBS})
add_dependencies(bench_plugin faceover_plugin)
target_compile_definitions(bench_plugin PRIVATE FACEOVER_PLUGIN_PATH="$<TARGET_FILE:faceover_plugin>"
  FACEOVER_DATA_CACHE="${PROJECT_SOURCE_DIR}/.cache")
