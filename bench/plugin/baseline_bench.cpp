// bench_plugin's baseline: copying one full RGBA-float frame. This file is first in
// bench_plugin's sources, so the copy registers, and runs, before every other
// benchmark: before any GL context and its llvmpipe threads exist and before the
// avatar benchmarks have allocated and freed their buffers. Run after them in the same
// process it read bimodally, 1.45 or 3.3-3.5 ms, against 1.59-1.76 ms alone
// (docs/performance.md, "The memcpy baseline"), which flattered every ratio.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace {

void BM_MemcpyFullFrameFloat(benchmark::State& state) {
  const size_t bytes = static_cast<size_t>(state.range(0)) * static_cast<size_t>(state.range(1)) * 16;
  std::vector<uint8_t> a(bytes, 1), b(bytes);
  for (auto _ : state) {
    std::memcpy(b.data(), a.data(), bytes);
    benchmark::DoNotOptimize(b.data());
  }
}

}  // namespace

BENCHMARK(BM_MemcpyFullFrameFloat)->Args({1280, 720})->Args({1920, 1080})->Unit(benchmark::kMicrosecond);
