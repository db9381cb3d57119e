// Puppetry and the avatar render (paper §3.2.5): weights per avatar, their load, the
// deformation per tick, the render per frame at 720p and 1080p on llvmpipe.
// Numbers and the command: docs/performance.md "Puppetry and avatar render".
#include <algorithm>
#include <chrono>
#include <optional>
#include <cmath>
#include <ctime>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "faceover/model/head.h"
#include "faceover/model/view.h"
#include "faceover/puppet/deformer.h"
#include "faceover/puppet/gpu_deformation.h"
#include "faceover/puppet/weights.h"

namespace {

using namespace faceover;

double process_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

const model::Head& head() {
  static const model::Head h = model::generate_generic_head();
  return h;
}

// The whole generic head filling the frame's height, as both render benches draw it.
render::Camera whole_head_camera(int w, int h) {
  const float height = (head().y_max - head().y_min) * 1.15f;
  const glm::vec3 target(0.0f, 0.5f * (head().y_min + head().y_max), 0.0f);
  return render::Camera::perspective(target + glm::vec3(0, 0, 1), target, {0, 1, 0}, 2 * std::atan(height / 2),
                                     static_cast<float>(w) / static_cast<float>(h), 0.1f, 5.0f);
}

const puppet::PuppetryWeights& weights(puppet::WeightMethod method) {
  static const puppet::PuppetryWeights bary = [] {
    puppet::WeightOptions o;
    o.method = puppet::WeightMethod::Barycentric;
    return puppet::compute_weights(head(), o);
  }();
  static const puppet::PuppetryWeights smooth = puppet::compute_weights(head());
  return method == puppet::WeightMethod::Barycentric ? bary : smooth;
}

// A talking, blinking, turning face: jaw, lips, brows, lids and head angles that change per tick.
puppet::FacePose pose_at(const mpeg4::Fapu& fapu, int tick) {
  anim::FapFileFrame f;
  const double s = std::sin(tick * 0.3);
  auto set = [&](int n, double v) {
    f.mask.set(static_cast<size_t>(n - 1));
    f.value[static_cast<size_t>(n - 1)] = v;
  };
  set(3, 300 + 200 * s);
  set(5, -(250 + 150 * s));
  set(31, 80 * s);
  set(32, 80 * s);
  set(19, 400 + 400 * s);
  set(20, 400 + 400 * s);
  set(48, 5000 * s);
  set(49, 12000 * s);
  set(50, 3000 * s);
  return puppet::pose_from_faps(f, fapu);
}

void BM_ComputeWeights(benchmark::State& state) {
  puppet::WeightOptions o;
  o.method = static_cast<puppet::WeightMethod>(state.range(0));
  (void)head();
  for (auto _ : state) benchmark::DoNotOptimize(puppet::compute_weights(head(), o));
  state.SetLabel(puppet::weight_method_name(o.method));
}
BENCHMARK(BM_ComputeWeights)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LoadWeights(benchmark::State& state) {
  const auto path = std::filesystem::temp_directory_path() / "faceover_bench_puppetry.bin";
  puppet::save_weights(path, weights(puppet::WeightMethod::Smooth));
  for (auto _ : state) benchmark::DoNotOptimize(puppet::load_weights(path, head()));
  std::filesystem::remove(path);
}
BENCHMARK(BM_LoadWeights)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DeformPerTick(benchmark::State& state) {
  const auto method = static_cast<puppet::WeightMethod>(state.range(0));
  puppet::Deformer deformer(head(), weights(method));
  int tick = 0;
  for (auto _ : state) benchmark::DoNotOptimize(deformer.deform(pose_at(deformer.fapu(), tick++)));
  state.SetLabel(puppet::weight_method_name(method));
}
BENCHMARK(BM_DeformPerTick)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The whole frame the player renders (head 1.15 x frame height), antialias 2 (the live
// layer's default) and 1, by CPU supersampling into RGBA32F (method 1, the old live
// route and the texture bakes') and by GL 4x multisampling into RGBA16F read back as
// half (method 2, the live layer's route), in the same run. all_threads_cpu_us is the
// CPU of every thread (llvmpipe's rasteriser threads included) per frame.
void BM_RenderFrame(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1)), aa = static_cast<int>(state.range(2));
  const auto method = static_cast<render::Antialiasing>(state.range(3));
  const render::TargetOptions options{aa, method,
                                      method == render::Antialiasing::Multisample ? render::Precision::Half
                                                                                  : render::Precision::Float32};
  puppet::Deformer deformer(head(), weights(puppet::WeightMethod::Smooth));
  render::Renderer renderer(w, h, options);
  model::AvatarView view(renderer, deformer.posed());
  const auto camera = whole_head_camera(w, h);
  const render::Lighting lighting;
  int tick = 0;
  double draw = 0, resolve = 0, readback = 0;
  const double cpu0 = process_cpu_us();
  for (auto _ : state) {
    deformer.deform(pose_at(deformer.fapu(), tick++));
    benchmark::DoNotOptimize(renderer.render_pixels(view.draw_items(), camera, glm::vec4(0.0f), lighting));
    const render::RenderTimes t = renderer.last_times();
    draw += t.draw_us;
    resolve += t.resolve_us;
    readback += t.readback_us;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["all_threads_cpu_us"] = (process_cpu_us() - cpu0) / n;
  state.counters["draw_us"] = draw / n;
  state.counters["resolve_us"] = resolve / n;
  state.counters["readback_us"] = readback / n;
  state.SetLabel(method == render::Antialiasing::Multisample ? "msaa+half" : "supersample+float");
}
BENCHMARK(BM_RenderFrame)
    ->Args({1280, 720, 2, 1})->Args({1280, 720, 2, 2})->Args({1280, 720, 1, 2})
    ->Args({1920, 1080, 2, 1})->Args({1920, 1080, 2, 2})->Args({1920, 1080, 1, 2})
    ->MinTime(2.0)->Unit(benchmark::kMillisecond)->UseRealTime();

// Deformation + upload + draw + readback per tick, by path (1 CPU: Deformer::deform,
// positions and normals uploaded every draw; 2 GPU: GpuDeformation::update, uniforms
// only, the vertex shader poses the static buffers), in one run, at 720p and 1080p with
// the player's GL 4x multisampling into RGBA16F (antialias 2) and without (1), and at
// the live layer's size (a 360 px box: the head a third of a 1080p frame high). deform_us
// is the CPU step alone (Deformer::deform or GpuDeformation::update); draw_us the
// renderer's draw stage (uploads, vertex and fragment work until glFinish).
void BM_DeformAndDraw(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1)), aa = static_cast<int>(state.range(2));
  const auto path = static_cast<puppet::DeformPath>(state.range(3));
  puppet::Deformer deformer(head(), weights(puppet::WeightMethod::Smooth));
  render::Renderer renderer(w, h, render::TargetOptions{aa, render::Antialiasing::Multisample, render::Precision::Half});
  model::AvatarView view(renderer, deformer.posed());
  std::optional<puppet::GpuDeformation> gpu;
  if (path == puppet::DeformPath::Gpu) gpu.emplace(deformer, renderer);
  const auto camera = whole_head_camera(w, h);
  const render::Lighting lighting;
  int tick = 0;
  double deform = 0, draw = 0;
  const double cpu0 = process_cpu_us();
  for (auto _ : state) {
    const puppet::FacePose pose = pose_at(deformer.fapu(), tick++);
    const auto t0 = std::chrono::steady_clock::now();
    if (gpu) gpu->update(pose);
    else deformer.deform(pose);
    deform += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(renderer.render_pixels(gpu ? gpu->draw_items(view) : view.draw_items(), camera, glm::vec4(0.0f), lighting));
    draw += renderer.last_times().draw_us;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["all_threads_cpu_us"] = (process_cpu_us() - cpu0) / n;
  state.counters["deform_us"] = deform / n;
  state.counters["draw_us"] = draw / n;
  if (gpu) {
    state.counters["controls"] = static_cast<double>(gpu->state().control_d.size());
    state.counters["rim_slots"] = static_cast<double>(gpu->state().rim_dy.size());
  }
  state.SetLabel(puppet::deform_path_name(path));
}
BENCHMARK(BM_DeformAndDraw)
    ->Args({360, 360, 2, 1})->Args({360, 360, 2, 2})
    ->Args({1280, 720, 1, 1})->Args({1280, 720, 1, 2})->Args({1280, 720, 2, 1})->Args({1280, 720, 2, 2})
    ->Args({1920, 1080, 1, 1})->Args({1920, 1080, 1, 2})->Args({1920, 1080, 2, 1})->Args({1920, 1080, 2, 2})
    ->MinTime(2.0)->Unit(benchmark::kMillisecond)->UseRealTime();

// Crease metric (reported as counters, not timed): the displacement field's discrete
// Laplacian |d_v - mean(d_neighbours)| over the face's skin vertices (in front, from the
// chin to the brows, FDP vertices and the mouth/eye seams' labelled vertices excluded),
// for a talking pose, as a fraction of the largest displacement. Piecewise-linear
// weights put all of it on the FDP triangles' edges (the creases); smooth weights
// spread it. rms and p99 over the vertices; lower is smoother.
void BM_CreaseMetric(benchmark::State& state) {
  const auto method = static_cast<puppet::WeightMethod>(state.range(0));
  puppet::Deformer deformer(head(), weights(method));
  const model::Head& h = head();
  const auto& mesh = h.part(model::Part::Skin).mesh;
  std::vector<std::vector<uint32_t>> neighbours(mesh.positions.size());
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      neighbours[mesh.indices[t + k]].push_back(mesh.indices[t + (k + 1) % 3]);
      neighbours[mesh.indices[t + (k + 1) % 3]].push_back(mesh.indices[t + k]);
    }
  std::vector<uint8_t> fdp_vertex(mesh.positions.size(), 0);
  for (const auto& [id, loc] : h.fdps)
    if (loc.part && *loc.part == model::Part::Skin) fdp_vertex[static_cast<size_t>(loc.vertex)] = 1;
  double rms = 0, p99 = 0;
  for (auto _ : state) {
    puppet::FacePose pose = pose_at(deformer.fapu(), 5);
    pose.head_rotation_rad = glm::vec3(0.0f);  // rigid, no crease: the FDP part only
    const auto& posed = deformer.deform(pose).part(model::Part::Skin).mesh.positions;
    std::vector<glm::vec3> d(posed.size());
    float largest = 0;
    for (size_t v = 0; v < d.size(); ++v) {
      d[v] = posed[v] - mesh.positions[v];
      largest = std::max(largest, glm::length(d[v]));
    }
    std::vector<float> lap;
    for (size_t v = 0; v < d.size(); ++v) {
      const glm::vec3 p = mesh.positions[v];
      if (fdp_vertex[v] || h.skin_regions[v] != model::SkinRegion::Face || p.z < 0.03f || p.y < -0.11f || p.y > 0.03f) continue;
      glm::vec3 mean(0.0f);
      for (uint32_t u : neighbours[v]) mean += d[u];
      mean /= static_cast<float>(neighbours[v].size());
      lap.push_back(glm::length(d[v] - mean) / largest);
    }
    std::sort(lap.begin(), lap.end());
    double sum = 0;
    for (float x : lap) sum += static_cast<double>(x) * x;
    rms = std::sqrt(sum / static_cast<double>(lap.size()));
    p99 = lap[lap.size() * 99 / 100];
  }
  state.counters["laplacian_rms"] = rms;
  state.counters["laplacian_p99"] = p99;
  state.SetLabel(puppet::weight_method_name(method));
}
BENCHMARK(BM_CreaseMetric)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
