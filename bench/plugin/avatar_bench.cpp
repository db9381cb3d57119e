// The avatar layer, stage by stage, beside a full-frame RGBA-float memcpy measured in
// the same run (baseline_bench.cpp, run first): render (GL draw, multisample resolve and half readback, on the render
// thread, each also timed alone),
// the layer write (float or half, with the key gain), and
// the layer clear (none with a 1.1 data window; the whole frame for a 1.0 host). The
// colour stage is absent per frame by design: the texture is converted into the working
// space once, at load (BM_AvatarTextureToWorking measures that once-only cost).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cstring>
#include <vector>

#include "avatar_layer.h"
#include "faceover/anim/fap_frame.h"
#include "faceover/colour/colour.h"
#include "layer_canvas.h"
#include "params.h"

namespace {

using namespace faceover::plugin;
using Clock = std::chrono::steady_clock;

double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

// CPU time of every thread of the process (the render thread and llvmpipe's own
// rasteriser threads included): what a frame costs on an unloaded machine, where wall
// times on this shared 2-core one are inflated by other people's builds.
double process_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

// Args: width, height, layer format (VSP_PIX_*), antialias factor, head height in % of
// the frame (0 = the default), back-face culling, antialiasing method
// (render::Antialiasing: 2 multisample the whole draw, 3 the silhouette only).
void BM_AvatarStages(benchmark::State& state) {
  const auto w = static_cast<uint32_t>(state.range(0)), h = static_cast<uint32_t>(state.range(1));
  const auto format = static_cast<uint32_t>(state.range(2));
  Settings settings = Settings::defaults();
  settings.antialias = state.range(3);
  if (state.range(4) > 0) settings.head_height = static_cast<double>(state.range(4)) / 100.0;
  settings.cull_back_faces = state.range(5) != 0;
  AvatarLayer avatar(nullptr, "faceover://default", "", FrameFormat{w, h, 1.0});
  avatar.set_antialiasing_method(static_cast<faceover::render::Antialiasing>(state.range(6)));
  const size_t bpp = format == VSP_PIX_RGBA16F ? 8 : 16;
  std::vector<uint8_t> pixels(size_t{w} * h * bpp);
  faceover::anim::FapFrame frame;
  frame.fap[47] = 3000;  // a little pitch and yaw, as a live head has
  frame.fap[48] = -5000;
  double colour_pass = 0, colour_readback = 0, coverage_pass = 0, coverage_tris = 0, render = 0, draw = 0, resolve = 0, readback = 0, write = 0, clear = 0, deform = 0, covered = 0;
  (void)avatar.render(frame, settings, {});  // load and open the context outside the timing
  const double cpu0 = process_cpu_us();
  for (auto _ : state) {
    VspLayer layer{sizeof layer, format, w, h, pixels.data(), static_cast<int64_t>(w * bpp), "lin_rec709", 0, 0, w, h};
    const auto t0 = Clock::now();
    LayerCanvas canvas(layer);
    canvas.reset();
    const auto t1 = Clock::now();
    AvatarTile tile = avatar.render(frame, settings, {});
    const auto t2 = Clock::now();
    canvas.put(tile.image(tile.tight), tile.origin + tile.tight.tl(), 1.0f);
    canvas.finish();
    const auto t3 = Clock::now();
    clear += us(t0, t1);
    write += us(t2, t3);
    deform += tile.times.deform_us;
    render += tile.times.render_us;
    draw += tile.times.draw_us;
    resolve += tile.times.resolve_us;
    readback += tile.times.readback_us;
    coverage_tris += static_cast<double>(tile.times.coverage_triangles);
    colour_pass += tile.times.colour_pass_us;
    colour_readback += tile.times.colour_readback_us;
    coverage_pass += tile.times.coverage_pass_us;
    covered += static_cast<double>(layer.data_width) * layer.data_height / (static_cast<double>(w) * h);
    benchmark::DoNotOptimize(pixels.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["all_threads_cpu_us"] = (process_cpu_us() - cpu0) / n;
  state.counters["deform_us"] = deform / n;
  state.counters["render_us"] = render / n;
  state.counters["draw_us"] = draw / n;
  state.counters["colour_pass_us"] = colour_pass / n;
  state.counters["colour_readback_us"] = colour_readback / n;
  state.counters["coverage_pass_us"] = coverage_pass / n;
  state.counters["resolve_us"] = resolve / n;
  state.counters["readback_us"] = readback / n;
  state.counters["write_us"] = write / n;
  state.counters["clear_us"] = clear / n;
  state.counters["window_frac"] = covered / n;
  state.counters["coverage_triangles"] = coverage_tris / n;
  const auto asset = load_avatar("", "faceover://default", "", "");
  state.counters["live_triangles"] = static_cast<double>(asset->live_triangles);
  state.counters["live_error_mm"] = static_cast<double>(asset->live_error_m) * 1e3;
  state.counters["triangles"] = static_cast<double>(asset->triangles);
}

// The same with a 1.0 host: no data window, every pixel cleared and written.
void BM_AvatarClearFullFrame(benchmark::State& state) {
  const auto w = static_cast<uint32_t>(state.range(0)), h = static_cast<uint32_t>(state.range(1));
  std::vector<float> pixels(size_t{w} * h * 4);
  for (auto _ : state) {
    VspLayer layer{offsetof(VspLayer, data_x), VSP_PIX_RGBA32F, w, h, pixels.data(), int64_t{w} * 16, "lin_rec709",
                   0, 0, 0, 0};
    LayerCanvas canvas(layer);
    canvas.reset();
    benchmark::DoNotOptimize(pixels.data());
  }
}

// Once per avatar load: OCIO converts the 1024² texture into another working space.
void BM_AvatarTextureToWorking(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(load_avatar("", "faceover://default", "acescg", ""));
}

}  // namespace

BENCHMARK(BM_AvatarStages)
    ->Args({1280, 720, VSP_PIX_RGBA16F, 2, 0, 1, 3})
    ->Args({1280, 720, VSP_PIX_RGBA16F, 2, 0, 1, 2})
    ->Args({1280, 720, VSP_PIX_RGBA16F, 1, 0, 1, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 2, 0, 1, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 2, 0, 1, 2})
    // The default (head 40 % of the frame height) at a half and a quarter of the height:
    // a quarter and a sixteenth of the pixels, the same triangles (per-pixel or
    // per-triangle cost?).
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 2, 20, 1, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 2, 10, 1, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA32F, 2, 0, 1, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 1, 0, 1, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 1, 0, 0, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 1, 5, 1, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 1, 5, 0, 3})
    ->Args({1920, 1080, VSP_PIX_RGBA16F, 4, 5, 1, 3})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();
BENCHMARK(BM_AvatarClearFullFrame)->Args({1920, 1080})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AvatarTextureToWorking)->Unit(benchmark::kMillisecond)->Iterations(2);
