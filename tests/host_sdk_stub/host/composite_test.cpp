#include "faceover/host/composite.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "faceover/support/error.h"

using namespace faceover::host;

namespace {

// Sets pixel (x, y) of a float or half layer.
void put(Layer& l, int x, int y, float r, float g, float b, float a) {
  if (l.format() == LayerFormat::rgba32f) {
    float* p = l.row_f32(y) + 4 * x;
    p[0] = r, p[1] = g, p[2] = b, p[3] = a;
  } else {
    half* p = l.row_f16(y) + 4 * x;
    p[0] = r, p[1] = g, p[2] = b, p[3] = a;
  }
}

Layer full(int w, int h, LayerFormat f = LayerFormat::rgba32f) {
  Layer l(w, h, f);
  l.set_window({0, 0, w, h});
  return l;
}

}  // namespace

TEST(HostComposite, PremultipliedOverInLinearLight) {
  Layer layer = full(3, 1);
  put(layer, 1, 0, 0.25f, 0.125f, 0.0f, 0.5f);  // half coverage, premultiplied
  put(layer, 2, 0, 0.8f, 0.2f, 0.1f, 1.0f);     // opaque; pixel 0 stays transparent
  const ImageRGBA plate(3, 1, 0.2f, 0.4f, 0.6f, 1.0f);
  ImageRGBA out;
  composite_over(layer, plate, out);
  ASSERT_EQ(out.width_px, 3);
  // Hand-computed: out = layer + plate * (1 - layer.a).
  EXPECT_FLOAT_EQ(out.at(0, 0)[0], 0.2f);
  EXPECT_FLOAT_EQ(out.at(0, 0)[3], 1.0f);
  EXPECT_FLOAT_EQ(out.at(1, 0)[0], 0.35f);
  EXPECT_FLOAT_EQ(out.at(1, 0)[1], 0.325f);
  EXPECT_FLOAT_EQ(out.at(1, 0)[2], 0.3f);
  EXPECT_FLOAT_EQ(out.at(1, 0)[3], 1.0f);
  EXPECT_FLOAT_EQ(out.at(2, 0)[0], 0.8f);
  EXPECT_FLOAT_EQ(out.at(2, 0)[2], 0.1f);
}

TEST(HostComposite, KeepsSceneLinearValuesAboveOne) {
  Layer layer = full(1, 1);
  put(layer, 0, 0, 4.0f, 2.0f, 0.0f, 0.5f);  // an emissive highlight
  const ImageRGBA plate(1, 1, 1.0f, 1.0f, 1.0f, 0.5f);
  ImageRGBA out;
  composite_over(layer, plate, out);
  EXPECT_FLOAT_EQ(out.at(0, 0)[0], 4.5f);
  EXPECT_FLOAT_EQ(out.at(0, 0)[3], 0.75f);
}

TEST(HostComposite, SizeMismatchIsAnError) {
  ImageRGBA out;
  EXPECT_THROW(composite_over(full(2, 2), ImageRGBA(2, 3), out), faceover::Error);
}

TEST(HostComposite, OnlyTheDataWindowIsBlended) {
  // Opaque red everywhere in the buffer, but the window is 2x1 at (1, 1): outside it
  // the layer is transparent whatever the buffer holds.
  Layer layer(4, 3, LayerFormat::rgba32f);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) put(layer, x, y, 1, 0, 0, 1);
  layer.set_window({1, 1, 2, 1});
  const ImageRGBA plate(4, 3, 0.1f, 0.2f, 0.3f, 1.0f);
  ImageRGBA out;
  composite_over(layer, plate, out);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      const bool inside = y == 1 && (x == 1 || x == 2);
      EXPECT_FLOAT_EQ(out.at(x, y)[0], inside ? 1.0f : 0.1f) << x << "," << y;
      EXPECT_FLOAT_EQ(out.at(x, y)[1], inside ? 0.0f : 0.2f) << x << "," << y;
    }
  }
  layer.make_transparent();
  composite_over(layer, plate, out);
  EXPECT_EQ(std::memcmp(out.pixels.data(), plate.pixels.data(), plate.pixels.size() * sizeof(float)), 0);
}

TEST(HostComposite, HalfLayerIsWithinHalfPrecisionOfTheFloatLayer) {
  Layer f = full(16, 16, LayerFormat::rgba32f);
  Layer h = full(16, 16, LayerFormat::rgba16f);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const float a = static_cast<float>(x) / 15.0f;
      const float c[4] = {a * 0.731f, a * 0.2f * static_cast<float>(y), a * 0.0123f, a};
      put(f, x, y, c[0], c[1], c[2], c[3]);
      put(h, x, y, c[0], c[1], c[2], c[3]);
    }
  }
  ImageRGBA plate(16, 16, 0.18f, 0.5f, 3.0f, 1.0f);
  ImageRGBA of, oh;
  composite_over(f, plate, of);
  composite_over(h, plate, oh);
  for (size_t i = 0; i < of.pixels.size(); ++i) {
    // Each half input is within 2^-11 relative of the float one; out = L + P (1 - a)
    // then differs by at most 2^-11 (|L| + |P|) (one rounding of L and one of a).
    const double bound = std::ldexp(1.0, -11) * (std::abs(of.pixels[i]) + std::abs(plate.pixels[i])) + 1e-7;
    EXPECT_NEAR(oh.pixels[i], of.pixels[i], bound) << i;
  }
}

TEST(HostComposite, InPlaceStacksLayersInOrder) {
  Layer under = full(1, 1), over = full(1, 1);
  put(under, 0, 0, 0.5f, 0, 0, 0.5f);
  put(over, 0, 0, 0, 0.25f, 0, 0.25f);
  ImageRGBA image(1, 1, 0, 0, 1, 1);
  composite_over_in_place(under, image);
  composite_over_in_place(over, image);
  // ((blue under 50 % red) under 25 % green): 0.5 * 0.75, 0.25, 0.5 * 0.75.
  EXPECT_FLOAT_EQ(image.at(0, 0)[0], 0.375f);
  EXPECT_FLOAT_EQ(image.at(0, 0)[1], 0.25f);
  EXPECT_FLOAT_EQ(image.at(0, 0)[2], 0.375f);
  EXPECT_FLOAT_EQ(image.at(0, 0)[3], 1.0f);
}

TEST(HostComposite, LayerRuleViolationsAreFoundAndLocated) {
  Layer ok = full(4, 2);
  put(ok, 1, 1, 0.5f, 0, 0, 0.5f);
  EXPECT_EQ(layer_rule_violation(ok), "");
  Layer glow = ok;
  put(glow, 2, 1, 0, 0.1f, 0, 0);  // colour where alpha is 0: not premultiplied
  EXPECT_EQ(layer_rule_violation(glow), "RGB non-zero where alpha is 0 at pixel (2, 1)");
  glow.set_window({0, 0, 2, 2});  // the bad pixel now lies outside the window
  EXPECT_EQ(layer_rule_violation(glow), "");
  Layer over = ok;
  put(over, 3, 0, 0, 0, 0, 1.5f);
  EXPECT_EQ(layer_rule_violation(over), "alpha outside [0, 1] at pixel (3, 0)");
  Layer nan = full(4, 2, LayerFormat::rgba16f);
  put(nan, 0, 1, 0, 0, std::nanf(""), 0.5f);
  EXPECT_EQ(layer_rule_violation(nan), "a non-finite value at pixel (0, 1)");
}

// composite_to_half (the tick's fused one-layer path, vectorised) gives, bit for bit,
// half(composite_over(...)) — the scalar reference — for float and half layers, full
// frame and odd windows (odd x and width exercise the one-pixel tail), and several layers.
TEST(HostComposite, CompositeToHalfIsBitIdenticalToOverThenHalf) {
  const int w = 37, h = 9;
  ImageRGBA plate(w, h);
  uint32_t seed = 7;
  const auto rnd = [&] { return static_cast<float>((seed = seed * 1664525u + 1013904223u) >> 8) / 16777216.0f; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = plate.at(x, y);
      p[0] = 2.0f * rnd(), p[1] = rnd(), p[2] = 0.5f * rnd(), p[3] = 1.0f;
    }
  const auto make = [&](LayerFormat f, PixelRect win) {
    Layer l(w, h, f);
    l.make_transparent();
    l.set_window(win);
    for (int y = win.y; y < win.y + win.height; ++y)
      for (int x = win.x; x < win.x + win.width; ++x) {
        const float a = (x + y) % 5 == 0 ? 0.0f : rnd();
        put(l, x, y, a * rnd(), a * rnd() * 3.0f, a * rnd(), a);
      }
    return l;
  };
  const auto check = [&](const std::vector<const Layer*>& stack, const char* what) {
    ImageRGBA want(w, h);
    std::memcpy(want.pixels.data(), plate.pixels.data(), plate.pixels.size() * sizeof(float));
    for (const Layer* l : stack) composite_over_in_place(*l, want);
    Layer out(w, h, LayerFormat::rgba16f);
    composite_to_half(plate, stack, out);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 4; ++c) {
          const half expect(want.at(x, y)[c]);
          ASSERT_EQ(out.row_f16(y)[4 * x + c].bits(), expect.bits()) << what << " at (" << x << ", " << y << ") c " << c;
        }
  };
  const Layer full_float = make(LayerFormat::rgba32f, {0, 0, w, h});
  const Layer full_half = make(LayerFormat::rgba16f, {0, 0, w, h});
  const Layer odd_float = make(LayerFormat::rgba32f, {3, 2, 13, 5});
  const Layer odd_half = make(LayerFormat::rgba16f, {5, 1, 20, 6});
  Layer empty(w, h, LayerFormat::rgba16f);
  empty.make_transparent();
  check({&full_float}, "full-frame float");
  check({&full_half}, "full-frame half");
  check({&odd_float}, "odd window float");
  check({&odd_half}, "odd window half");
  check({&empty}, "empty window");
  check({&odd_float, &odd_half}, "two layers");
}
