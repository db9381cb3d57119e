#include "faceover/host/composite.h"

#include <cmath>
#include <cstring>
#include <type_traits>

#include "faceover/support/error.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define FACEOVER_HOST_HAS_AVX_OVER 1
#endif

namespace faceover::host {
namespace {

// One RGBA pixel as a vector register; scalar * vector broadcasts.
typedef float Px __attribute__((vector_size(16)));

inline Px load(const float* p) {
  Px v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, Px v) { std::memcpy(p, &v, sizeof v); }

inline Px load(const half* p) { return Px{p[0], p[1], p[2], p[3]}; }

template <typename T>
void over_row(const T* l, float* io, int n) {
  for (int i = 0; i < n; ++i, l += 4, io += 4) {
    const Px lv = load(l);
    store(io, lv + load(io) * (1.0f - lv[3]));
  }
}

#ifdef FACEOVER_HOST_HAS_AVX_OVER
// One layer segment over the plate straight into the half output, two pixels per AVX
// register, with the same operations in the same order as over_row (L + P · (1 − L.a),
// no FMA), so the result is bit-identical to the scalar path; F16C rounds to half.
template <typename T>
__attribute__((target("f16c,avx"))) void over_to_half_avx(const T* l, const float* p, half* out, int n) {
  const __m256 one = _mm256_set1_ps(1.0f);
  int i = 0;
  for (; i + 2 <= n; i += 2, l += 8, p += 8, out += 8) {
    __m256 lv;
    if constexpr (std::is_same_v<T, float>) {
      lv = _mm256_loadu_ps(l);
    } else {
      lv = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(l)));
    }
    const __m256 a = _mm256_permute_ps(lv, 0xFF);  // each pixel's alpha on its 4 lanes
    const __m256 o = _mm256_add_ps(lv, _mm256_mul_ps(_mm256_loadu_ps(p), _mm256_sub_ps(one, a)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm256_cvtps_ph(o, _MM_FROUND_TO_NEAREST_INT));
  }
  if (i < n) {
    float tail[4];
    std::memcpy(tail, p, sizeof tail);
    over_row(l, tail, 1);
    convert_to_half(tail, out, 4);
  }
}

bool cpu_has_avx_f16c() {
  static const bool has = __builtin_cpu_supports("f16c") && __builtin_cpu_supports("avx");
  return has;
}
#endif

void check_sizes(const Layer& layer, const ImageRGBA& image) {
  if (layer.width_px() != image.width_px || layer.height_px() != image.height_px) {
    throw Error("composite: layer is " + std::to_string(layer.width_px()) + "x" + std::to_string(layer.height_px()) +
                " but plate is " + std::to_string(image.width_px) + "x" + std::to_string(image.height_px));
  }
}

}  // namespace

void composite_over_in_place(const Layer& layer, ImageRGBA& image) {
  check_sizes(layer, image);
  const PixelRect& w = layer.window();
  for (int y = w.y; y < w.y + w.height; ++y) {
    float* io = image.at(w.x, y);
    if (layer.format() == LayerFormat::rgba32f) {
      over_row(layer.row_f32(y) + 4 * w.x, io, w.width);
    } else {
      over_row(layer.row_f16(y) + 4 * w.x, io, w.width);
    }
  }
}

void composite_over(const Layer& layer, const ImageRGBA& plate, ImageRGBA& out) {
  check_sizes(layer, plate);
  if (out.width_px != plate.width_px || out.height_px != plate.height_px) out = ImageRGBA(plate.width_px, plate.height_px);
  // Outside the window the layer is transparent: the output is the plate.
  std::memcpy(out.pixels.data(), plate.pixels.data(), plate.pixels.size() * sizeof(float));
  composite_over_in_place(layer, out);
}

void composite_to_half(const ImageRGBA& plate, const std::vector<const Layer*>& layers, Layer& out) {
  if (out.format() != LayerFormat::rgba16f || out.width_px() != plate.width_px || out.height_px() != plate.height_px) {
    throw Error("composite: the output must be an RGBA16F layer of the plate's size");
  }
  for (const Layer* l : layers) check_sizes(*l, plate);
  const int w = plate.width_px;
  const auto n = static_cast<std::size_t>(w) * 4;
  thread_local std::vector<float> row;
  row.resize(n);
#ifdef FACEOVER_HOST_HAS_AVX_OVER
  const bool fused = layers.size() == 1 && cpu_has_avx_f16c();
#else
  const bool fused = false;
#endif
  for (int y = 0; y < plate.height_px; ++y) {
    const float* src = plate.at(0, y);
#ifdef FACEOVER_HOST_HAS_AVX_OVER
    if (fused) {
      // One layer (the common case): one pass, plate → half outside the window, the
      // "over" straight into half inside it; no row buffer.
      const Layer& l = *layers.front();
      const PixelRect& r = l.window();
      half* dst = out.row_f16(y);
      if (y < r.y || y >= r.y + r.height || r.width <= 0) {
        convert_to_half(src, dst, n);
        continue;
      }
      convert_to_half(src, dst, static_cast<std::size_t>(r.x) * 4);
      if (l.format() == LayerFormat::rgba32f) {
        over_to_half_avx(l.row_f32(y) + 4 * r.x, src + 4 * r.x, dst + 4 * r.x, r.width);
      } else {
        over_to_half_avx(l.row_f16(y) + 4 * r.x, src + 4 * r.x, dst + 4 * r.x, r.width);
      }
      const std::size_t done = static_cast<std::size_t>(r.x + r.width) * 4;
      convert_to_half(src + done, dst + done, n - done);
      continue;
    }
#endif
    (void)fused;
    bool any = false;
    for (const Layer* l : layers) {
      const PixelRect& r = l->window();
      if (y < r.y || y >= r.y + r.height) continue;
      if (!any) std::memcpy(row.data(), src, n * sizeof(float));
      any = true;
      float* io = row.data() + 4 * r.x;
      if (l->format() == LayerFormat::rgba32f) {
        over_row(l->row_f32(y) + 4 * r.x, io, r.width);
      } else {
        over_row(l->row_f16(y) + 4 * r.x, io, r.width);
      }
    }
    convert_to_half(any ? row.data() : src, out.row_f16(y), n);
  }
  out.set_window({0, 0, plate.width_px, plate.height_px});
}

void copy_window_as_half(const Layer& src, Layer& dst) {
  if (dst.format() != LayerFormat::rgba16f || dst.width_px() != src.width_px() || dst.height_px() != src.height_px()) {
    throw Error("layer copy: the destination must be an RGBA16F layer of the same size");
  }
  const PixelRect& r = src.window();
  const auto n = static_cast<std::size_t>(r.width) * 4;
  for (int y = r.y; y < r.y + r.height; ++y) {
    if (src.format() == LayerFormat::rgba16f) {
      std::memcpy(dst.row_f16(y) + 4 * r.x, src.row_f16(y) + 4 * r.x, n * sizeof(half));
    } else {
      convert_to_half(src.row_f32(y) + 4 * r.x, dst.row_f16(y) + 4 * r.x, n);
    }
  }
  dst.set_window(r);
}

namespace {

// The first pixel of `n` RGBA pixels at `p` that breaks the rules, or -1. The common
// case (every pixel fine) is one branch-light pass the compiler vectorises.
template <typename T>
int first_bad_pixel(const T* p, int n) {
  bool bad = false;
  for (int i = 0; i < n; ++i) {
    const float r = static_cast<float>(p[4 * i]), g = static_cast<float>(p[4 * i + 1]);
    const float b = static_cast<float>(p[4 * i + 2]), a = static_cast<float>(p[4 * i + 3]);
    // NaN fails every comparison; v * 0 is NaN for an infinite v.
    const bool ok = a >= 0.0f && a <= 1.0f && r * 0.0f == 0.0f && g * 0.0f == 0.0f && b * 0.0f == 0.0f && (a != 0.0f || (r == 0.0f && g == 0.0f && b == 0.0f));
    bad |= !ok;
  }
  if (!bad) return -1;
  for (int i = 0; i < n; ++i) {
    const float r = static_cast<float>(p[4 * i]), g = static_cast<float>(p[4 * i + 1]);
    const float b = static_cast<float>(p[4 * i + 2]), a = static_cast<float>(p[4 * i + 3]);
    const bool ok = a >= 0.0f && a <= 1.0f && r * 0.0f == 0.0f && g * 0.0f == 0.0f && b * 0.0f == 0.0f && (a != 0.0f || (r == 0.0f && g == 0.0f && b == 0.0f));
    if (!ok) return i;
  }
  return -1;
}

}  // namespace

std::string layer_rule_violation(const Layer& layer) {
  const PixelRect& w = layer.window();
  for (int y = w.y; y < w.y + w.height; ++y) {
    const int i = layer.format() == LayerFormat::rgba32f ? first_bad_pixel(layer.row_f32(y) + 4 * w.x, w.width)
                                                         : first_bad_pixel(layer.row_f16(y) + 4 * w.x, w.width);
    if (i < 0) continue;
    const int x = w.x + i;
    float p[4];
    layer.pixel(x, y, p);
    const float a = p[3];
    const bool finite = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]) && std::isfinite(a);
    const bool alpha_ok = a >= 0.0f && a <= 1.0f;
    return std::string(!finite     ? "a non-finite value"
                       : !alpha_ok ? "alpha outside [0, 1]"
                                   : "RGB non-zero where alpha is 0") +
           " at pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
  }
  return {};
}

}  // namespace faceover::host
