// Host-side cost of one frame (everything vshost does per tick except the plugin's own
// process()), piece by piece, each beside the baseline it is judged against, measured in
// the same run: a memcpy of the same float frame, OCIO's CPU processor over the full
// frame, EXR writing uncompressed. Arg 0 of every benchmark is the frame height (720 or
// 1080, 16:9). scripts/bench runs it and writes the tables of docs/performance.md:
//   build/bin/bench_host --benchmark_min_time=0.5
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <string>

#include "faceover/boundary/timecode.h"
#include "faceover/colour/colour.h"
#include "faceover/host/composite.h"
#include "faceover/host/display_lut.h"
#include "faceover/host/exr_output.h"
#include "faceover/host/image.h"
#include "faceover/host/layer.h"
#include "faceover/host/plate_lut.h"
#include "faceover/host/sidecar.h"

using namespace faceover;
using namespace faceover::host;
namespace fs = std::filesystem;

namespace {

int width_for(int64_t height) { return static_cast<int>(height * 16 / 9); }

const colour::ColourConfig& config() {
  static const colour::ColourConfig c = colour::ColourConfig::load(colour::kDefaultConfigUri);
  return c;
}

// A layer like the avatar's: a soft-edged head-sized disc; `window` = the data window is
// its bounding box (ABI 1.1), else the whole frame (ABI 1.0).
Layer make_layer(int w, int h, LayerFormat format, bool window) {
  ImageRGBA im(w, h);
  const float r = 0.18f * static_cast<float>(h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float dx = static_cast<float>(x - w / 2) / r;
      const float dy = static_cast<float>(y - h / 2) / r;
      const float a = std::clamp(1.5f - 1.5f * (dx * dx + dy * dy), 0.0f, 1.0f);
      float* p = im.at(x, y);
      p[0] = 0.6f * a, p[1] = 0.4f * a, p[2] = 0.3f * a, p[3] = a;
    }
  }
  Layer l = Layer::copy_of(im, format);
  if (window) {
    const int side = static_cast<int>(2 * r) + 2;
    l.set_window({w / 2 - side / 2, h / 2 - side / 2, side, side});
  }
  return l;
}

FrameRecord make_record() {
  FrameRecord r;
  r.timecode = Timecode::parse("10:00:00:00", FrameRate::parse("25"));
  r.face.struct_size = sizeof(VspFaceFrame);
  r.face.timecode = to_vsp(r.timecode);
  r.face.tracked = 1;
  r.face.fap_mask[0] = ~0ull;
  r.face.fap_mask[1] = 0xF;
  r.layer_composited = true;
  return r;
}

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("bench_host_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void bytes(benchmark::State& state, std::size_t n) { state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * n)); }

// Baseline: a memcpy of one RGBA float frame.
void BM_MemcpyFloatFrame(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const ImageRGBA src(w, h, 0.18f, 0.18f, 0.18f, 1.0f);
  ImageRGBA dst(w, h);
  for (auto _ : state) {
    std::memcpy(dst.pixels.data(), src.pixels.data(), src.pixels.size() * sizeof(float));
    benchmark::DoNotOptimize(dst.pixels.data());
    benchmark::ClobberMemory();
  }
  bytes(state, src.pixels.size() * sizeof(float));
}
BENCHMARK(BM_MemcpyFloatFrame)->Arg(720)->Arg(1080)->Unit(benchmark::kMillisecond);

// The composite the tick does: plate (float) + layer → the half frame the EXR and the
// preview read. Arg 1: 0 = a full-frame float layer (ABI 1.0), 1 = a half layer with a
// head-sized data window (ABI 1.1).
void BM_CompositeToHalf(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const bool windowed = state.range(1) != 0;
  const Layer layer = make_layer(w, h, windowed ? LayerFormat::rgba16f : LayerFormat::rgba32f, windowed);
  const ImageRGBA plate(w, h, 0.18f, 0.18f, 0.18f, 1.0f);
  Layer out(w, h, LayerFormat::rgba16f);
  state.SetLabel(windowed ? "half layer, head window" : "float layer, full frame");
  for (auto _ : state) {
    composite_to_half(plate, {&layer}, out);
    benchmark::DoNotOptimize(out.row_f16(0));
  }
}
BENCHMARK(BM_CompositeToHalf)->ArgsProduct({{720, 1080}, {0, 1}})->Unit(benchmark::kMillisecond);

// The layer's hand-off copy (its window into the output frame, as half).
void BM_LayerHandOff(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const bool windowed = state.range(1) != 0;
  const Layer layer = make_layer(w, h, windowed ? LayerFormat::rgba16f : LayerFormat::rgba32f, windowed);
  Layer out(w, h, LayerFormat::rgba16f);
  state.SetLabel(windowed ? "half layer, head window" : "float layer, full frame");
  for (auto _ : state) {
    copy_window_as_half(layer, out);
    benchmark::DoNotOptimize(out.row_f16(0));
  }
}
BENCHMARK(BM_LayerHandOff)->ArgsProduct({{720, 1080}, {0, 1}})->Unit(benchmark::kMillisecond);

// Baseline for the colour path: OCIO's CPU processor over the full float frame.
void BM_OcioCpuDisplayView(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const colour::Processor p = config().display_view("lin_rec709", "sRGB Monitor", "sRGB");
  const ImageRGBA src(w, h, 0.18f, 0.18f, 0.18f, 1.0f);
  ImageRGBA img;
  for (auto _ : state) {
    img = src;
    p.apply(img.pixels.data(), w, h, 4);
    benchmark::DoNotOptimize(img.pixels.data());
  }
}
BENCHMARK(BM_OcioCpuDisplayView)->Arg(720)->Arg(1080)->Unit(benchmark::kMillisecond);

// A video plate frame as OpenCV decodes it (8-bit BGR, random codes) into the working
// space. Baseline: the codes as floats, then OCIO's CPU processor over the full frame
// (what vshost did per tick before the table). Arg 1: 0 = lin_rec709 (one look-up per
// channel), 1 = acescg (a curve then a matrix: three table rows summed).
std::vector<uint8_t> random_bgr(int w, int h) {
  std::vector<uint8_t> px(static_cast<size_t>(w) * h * 3);
  uint32_t x = 12345;
  for (auto& v : px) v = static_cast<uint8_t>((x = x * 1664525u + 1013904223u) >> 24);
  return px;
}

void BM_OcioCpuPlate(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const colour::Processor p = config().processor("srgb_texture", state.range(1) == 0 ? "lin_rec709" : "acescg");
  const auto bgr = random_bgr(w, h);
  ImageRGBA img(w, h);
  for (auto _ : state) {
    for (size_t i = 0, n = static_cast<size_t>(w) * h; i < n; ++i) {
      float* d = img.pixels.data() + i * 4;
      d[0] = static_cast<float>(bgr[i * 3 + 2]) * (1.0f / 255.0f);
      d[1] = static_cast<float>(bgr[i * 3 + 1]) * (1.0f / 255.0f);
      d[2] = static_cast<float>(bgr[i * 3]) * (1.0f / 255.0f);
      d[3] = 1.0f;
    }
    p.apply(img.pixels.data(), w, h, 4);
    benchmark::DoNotOptimize(img.pixels.data());
  }
}
BENCHMARK(BM_OcioCpuPlate)->ArgsProduct({{720, 1080}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_PlateLut(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const PlateLut lut(config().processor("srgb_texture", state.range(1) == 0 ? "lin_rec709" : "acescg"), 8);
  if (!lut.baked()) state.SkipWithError(lut.why_not_baked().c_str());
  const auto bgr = random_bgr(w, h);
  ImageRGBA img(w, h);
  for (auto _ : state) {
    lut.apply(bgr.data(), w, h, 3, static_cast<size_t>(w) * 3, img);
    benchmark::DoNotOptimize(img.pixels.data());
  }
}
BENCHMARK(BM_PlateLut)->ArgsProduct({{720, 1080}, {0, 1}})->Unit(benchmark::kMillisecond);

// The preview's display transform as vshost runs it: the baked table, half → 8-bit BGR.
void BM_DisplayLut(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const DisplayLut lut(config().display_view("lin_rec709", "sRGB Monitor", "sRGB"));
  if (!lut.baked()) state.SkipWithError(lut.why_not_baked().c_str());
  const Layer frame = Layer::copy_of(ImageRGBA(w, h, 0.18f, 0.5f, 2.0f, 1.0f), LayerFormat::rgba16f);
  std::vector<uint8_t> bgr(static_cast<size_t>(w) * h * 3);
  for (auto _ : state) {
    lut.apply(frame.row_f16(0), w, h, static_cast<size_t>(w) * 4, bgr.data(), static_cast<size_t>(w) * 3);
    benchmark::DoNotOptimize(bgr.data());
  }
}
BENCHMARK(BM_DisplayLut)->Arg(720)->Arg(1080)->Unit(benchmark::kMillisecond);

// Arg 1: compression (ExrCompression value); OpenEXR on 2 worker threads, as vshost on
// this machine. "none" is the baseline: the same bytes uncompressed.
void BM_WriteExr(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const auto compression = static_cast<ExrCompression>(state.range(1));
  set_exr_thread_count(2);
  state.SetLabel(exr_compression_name(compression));
  const fs::path d = scratch();
  const Layer layer = make_layer(w, h, LayerFormat::rgba16f, true);
  Layer comp(w, h, LayerFormat::rgba16f);
  composite_to_half(ImageRGBA(w, h, 0.18f, 0.18f, 0.18f, 1.0f), {&layer}, comp);
  const FrameRecord rec = make_record();
  ExrSettings settings;
  settings.chromaticities = chromaticities_for("lin_rec709");
  settings.compression = compression;
  for (auto _ : state) write_frame_exr(d / "frame.exr", &comp, {{&layer, &rec}}, settings);
  state.counters["MB"] = static_cast<double>(fs::file_size(d / "frame.exr")) / 1e6;
  fs::remove_all(d);
}
BENCHMARK(BM_WriteExr)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // count OpenEXR's worker threads too
    ->UseRealTime()
    ->ArgsProduct({{720, 1080},
                   {static_cast<int>(ExrCompression::none), static_cast<int>(ExrCompression::zips),
                    static_cast<int>(ExrCompression::zip), static_cast<int>(ExrCompression::piz),
                    static_cast<int>(ExrCompression::dwaa), static_cast<int>(ExrCompression::dwab)}});

void BM_SidecarAppend(benchmark::State& state) {
  const fs::path d = scratch();
  FaceSidecar s(d / "faces.jsonl");
  FrameRecord rec = make_record();
  for (auto _ : state) {
    s.append(rec, 123);
    ++rec.tick_index;
  }
  fs::remove_all(d);
}
BENCHMARK(BM_SidecarAppend)->Unit(benchmark::kMicrosecond);

// The tick thread's own work per tick (all but process()): the layer hand-off and the
// composite into the output frame. Arg 1 as BM_CompositeToHalf.
void BM_TickThreadWork(benchmark::State& state) {
  const int h = static_cast<int>(state.range(0)), w = width_for(h);
  const bool windowed = state.range(1) != 0;
  const Layer layer = make_layer(w, h, windowed ? LayerFormat::rgba16f : LayerFormat::rgba32f, windowed);
  const ImageRGBA plate(w, h, 0.18f, 0.18f, 0.18f, 1.0f);
  Layer out(w, h, LayerFormat::rgba16f), copy(w, h, LayerFormat::rgba16f);
  state.SetLabel(windowed ? "half layer, head window" : "float layer, full frame");
  for (auto _ : state) {
    copy_window_as_half(layer, copy);
    composite_to_half(plate, {&layer}, out);
    benchmark::DoNotOptimize(out.row_f16(0));
  }
}
BENCHMARK(BM_TickThreadWork)->ArgsProduct({{720, 1080}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
