// Facial modelling timings (paper §2): the generic head, RBF conformance, the pelted
// texture, a package write. Numbers and the command: docs/performance.md.
#include <filesystem>

#include <benchmark/benchmark.h>

#include "faceover/model/conform.h"
#include "faceover/model/features.h"
#include "faceover/model/head.h"
#include "faceover/model/package.h"
#include "faceover/model/synthetic.h"
#include "faceover/model/texture.h"

namespace {

using namespace faceover::model;

const Head& generic() {
  static const Head h = generate_generic_head();
  return h;
}

const SyntheticPhotos& photos() {
  static const SyntheticPhotos p = photograph(generic());
  return p;
}

void BM_GenerateGenericHead(benchmark::State& state) {
  GenericHeadOptions o;
  o.texture_size_px = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(generate_generic_head(o));
}
BENCHMARK(BM_GenerateGenericHead)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FeaturePoints(benchmark::State& state) {
  (void)photos();  // build the fixture outside the timed loop
  for (auto _ : state) benchmark::DoNotOptimize(feature_points(photos().markup, generic()));
}
BENCHMARK(BM_FeaturePoints)->Unit(benchmark::kMicrosecond);

void BM_Conform(benchmark::State& state) {
  const FeaturePoints f = feature_points(photos().markup, generic());
  RbfOptions o;
  o.kernel = state.range(0) == 3 ? RbfKernel::Triharmonic : RbfKernel::Biharmonic;
  for (auto _ : state) benchmark::DoNotOptimize(conform(generic(), f.head_space, o));
  state.counters["skin_vertices"] = static_cast<double>(generic().part(Part::Skin).mesh.positions.size());
}
BENCHMARK(BM_Conform)->Arg(3)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PeltedTexture(benchmark::State& state) {
  const FeaturePoints f = feature_points(photos().markup, generic());
  TextureOptions o;
  o.size_px = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(pelted_texture(generic(), generic(), photos().front, photos().side, f.projection, o));
}
BENCHMARK(BM_PeltedTexture)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WritePackage(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "faceover_bench_pkg";
  for (auto _ : state) write_package(dir, generic(), {});
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_WritePackage)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
