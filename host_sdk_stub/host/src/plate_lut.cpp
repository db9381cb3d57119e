#include "faceover/host/plate_lut.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "faceover/support/error.h"

namespace faceover::host {
namespace {

// Half-float precision: 11 significant bits, subnormals below 2^-14.
bool within_half(float a, float b) {
  return std::abs(a - b) <= std::max(std::ldexp(std::abs(b), -11), std::ldexp(1.0f, -24));
}

}  // namespace

PlateLut::PlateLut(colour::Processor processor, int bits) : processor_(std::move(processor)), bits_(bits) {
  if (bits != 8 && bits != 16) throw Error("PlateLut: bits must be 8 or 16, not " + std::to_string(bits));
  const int n = 1 << bits;
  const float scale = 1.0f / static_cast<float>(n - 1);
  // Channel c's row: code v on channel c alone, the others 0.
  std::vector<float> rows(static_cast<size_t>(3) * n * 3, 0.0f);
  for (int c = 0; c < 3; ++c) {
    for (int v = 0; v < n; ++v) rows[(static_cast<size_t>(c) * n + v) * 3 + c] = static_cast<float>(v) * scale;
  }
  processor_.apply(rows.data(), 3 * n, 1, 3);
  float zero[3] = {0.0f, 0.0f, 0.0f};
  processor_.apply_rgb(zero);
  // Fold −2·processor(0) into channel 0's row, so apply() only adds.
  std::vector<float> table = rows;
  for (int v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k) table[static_cast<size_t>(v) * 3 + k] -= 2.0f * zero[k];
  }
  bool diagonal = zero[0] == 0.0f && zero[1] == 0.0f && zero[2] == 0.0f;
  for (int c = 0; c < 3 && diagonal; ++c) {
    for (int v = 0; v < n && diagonal; ++v) {
      for (int k = 0; k < 3; ++k) {
        if (k != c && rows[(static_cast<size_t>(c) * n + v) * 3 + k] != 0.0f) diagonal = false;
      }
    }
  }
  // Probes: the grey ramp (every code) and random triples, through the processor.
  std::mt19937 rng(20261216);
  std::uniform_int_distribution<int> pick(0, n - 1);
  const int probes = n + 4096;
  std::vector<int> codes(static_cast<size_t>(probes) * 3);
  for (int i = 0; i < probes; ++i) {
    for (int c = 0; c < 3; ++c) codes[static_cast<size_t>(i) * 3 + c] = i < n ? i : pick(rng);
  }
  std::vector<float> want(codes.size());
  for (size_t i = 0; i < codes.size(); ++i) want[i] = static_cast<float>(codes[i]) * scale;
  processor_.apply(want.data(), probes, 1, 3);
  bool ok = true;
  for (int i = 0; i < probes; ++i) {
    for (int k = 0; k < 3; ++k) {
      float got = 0.0f;
      for (int c = 0; c < 3; ++c) got += table[(static_cast<size_t>(c) * n + codes[static_cast<size_t>(i) * 3 + c]) * 3 + k];
      const float w = want[static_cast<size_t>(i) * 3 + k];
      worst_ = std::max(worst_, std::abs(got - w));
      if (!within_half(got, w)) ok = false;
    }
  }
  if (!ok) {
    why_not_ = "the plate transform is not a per-channel curve and a matrix (a table differs from OCIO's CPU processor by "
               "up to " + std::to_string(worst_) + ")";
    return;
  }
  diagonal_ = diagonal;
  if (diagonal_) {
    table_.resize(static_cast<size_t>(3) * n);
    for (int c = 0; c < 3; ++c) {
      for (int v = 0; v < n; ++v) table_[static_cast<size_t>(c) * n + v] = rows[(static_cast<size_t>(c) * n + v) * 3 + c];
    }
  } else {
    table_ = std::move(table);
  }
}

namespace {

template <typename Code>
void bake_rows(const uint8_t* codes, int width, int height, int ch, std::size_t row_bytes, ImageRGBA& out,
               const float* table, int n, bool diagonal) {
  // OpenCV's order: B, G, R(, A); grey is one channel for all three.
  const int ir = ch == 1 ? 0 : 2, ig = ch == 1 ? 0 : 1, ib = 0;
  const float* tr = table;
  const float* tg = table + (diagonal ? n : 3 * n);
  const float* tb = table + (diagonal ? 2 * n : 6 * n);
  for (int y = 0; y < height; ++y) {
    const Code* s = reinterpret_cast<const Code*>(codes + static_cast<std::size_t>(y) * row_bytes);
    float* d = out.at(0, y);
    if (diagonal) {
      for (int x = 0; x < width; ++x, s += ch, d += 4) {
        d[0] = tr[s[ir]];
        d[1] = tg[s[ig]];
        d[2] = tb[s[ib]];
        d[3] = 1.0f;
      }
    } else {
      for (int x = 0; x < width; ++x, s += ch, d += 4) {
        const float* r = tr + 3 * static_cast<std::size_t>(s[ir]);
        const float* g = tg + 3 * static_cast<std::size_t>(s[ig]);
        const float* b = tb + 3 * static_cast<std::size_t>(s[ib]);
        d[0] = r[0] + g[0] + b[0];
        d[1] = r[1] + g[1] + b[1];
        d[2] = r[2] + g[2] + b[2];
        d[3] = 1.0f;
      }
    }
  }
}

template <typename Code>
void code_rows_as_float(const uint8_t* codes, int width, int height, int ch, std::size_t row_bytes, ImageRGBA& out,
                        float scale) {
  const int ir = ch == 1 ? 0 : 2, ig = ch == 1 ? 0 : 1;
  for (int y = 0; y < height; ++y) {
    const Code* s = reinterpret_cast<const Code*>(codes + static_cast<std::size_t>(y) * row_bytes);
    float* d = out.at(0, y);
    for (int x = 0; x < width; ++x, s += ch, d += 4) {
      d[0] = static_cast<float>(s[ir]) * scale;
      d[1] = static_cast<float>(s[ig]) * scale;
      d[2] = static_cast<float>(s[0]) * scale;
      d[3] = 1.0f;
    }
  }
}

}  // namespace

void PlateLut::apply(const void* codes, int width, int height, int channels, std::size_t row_bytes,
                     ImageRGBA& out) const {
  if (channels != 1 && channels != 3 && channels != 4) {
    throw Error("PlateLut: cannot convert an image of " + std::to_string(channels) + " channel(s) (1, 3 or 4)");
  }
  if (out.width_px != width || out.height_px != height) out = ImageRGBA(width, height);
  const auto* bytes = static_cast<const uint8_t*>(codes);
  const int n = 1 << bits_;
  if (baked()) {
    if (bits_ == 8) {
      bake_rows<uint8_t>(bytes, width, height, channels, row_bytes, out, table_.data(), n, diagonal_);
    } else {
      bake_rows<uint16_t>(bytes, width, height, channels, row_bytes, out, table_.data(), n, diagonal_);
    }
    return;
  }
  // Not bakeable: the codes as floats, then the CPU processor.
  const float scale = 1.0f / static_cast<float>(n - 1);
  if (bits_ == 8) {
    code_rows_as_float<uint8_t>(bytes, width, height, channels, row_bytes, out, scale);
  } else {
    code_rows_as_float<uint16_t>(bytes, width, height, channels, row_bytes, out, scale);
  }
  if (!processor_.is_no_op()) processor_.apply(out.pixels.data(), out.width_px, out.height_px, 4);
}

}  // namespace faceover::host
