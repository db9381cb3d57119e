#include "faceover/host/composite.h"

#include <gtest/gtest.h>

#include <cmath>

#include "faceover/support/error.h"

using faceover::host::composite_over;
using faceover::host::ImageRGBA;

TEST(HostComposite, PremultipliedOverInLinearLight) {
  ImageRGBA layer(3, 1);
  float* l0 = layer.at(0, 0);  // transparent
  float* l1 = layer.at(1, 0);  // half coverage, premultiplied
  float* l2 = layer.at(2, 0);  // opaque
  l1[0] = 0.25f, l1[1] = 0.125f, l1[2] = 0.0f, l1[3] = 0.5f;
  l2[0] = 0.8f, l2[1] = 0.2f, l2[2] = 0.1f, l2[3] = 1.0f;
  (void)l0;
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
  ImageRGBA layer(1, 1, 4.0f, 2.0f, 0.0f, 0.5f);  // an emissive highlight
  const ImageRGBA plate(1, 1, 1.0f, 1.0f, 1.0f, 0.5f);
  ImageRGBA out;
  composite_over(layer, plate, out);
  EXPECT_FLOAT_EQ(out.at(0, 0)[0], 4.5f);
  EXPECT_FLOAT_EQ(out.at(0, 0)[3], 0.75f);
}

TEST(HostComposite, SizeMismatchIsAnError) {
  ImageRGBA out;
  EXPECT_THROW(composite_over(ImageRGBA(2, 2), ImageRGBA(2, 3), out), faceover::Error);
}

TEST(HostComposite, LayerRuleViolationsAreFoundAndLocated) {
  ImageRGBA ok(4, 2);
  ok.at(1, 1)[0] = 0.5f;
  ok.at(1, 1)[3] = 0.5f;
  EXPECT_EQ(faceover::host::layer_rule_violation(ok), "");
  ImageRGBA glow = ok;
  glow.at(2, 1)[1] = 0.1f;  // colour where alpha is 0: not premultiplied
  EXPECT_EQ(faceover::host::layer_rule_violation(glow), "RGB non-zero where alpha is 0 at pixel (2, 1)");
  ImageRGBA over = ok;
  over.at(3, 0)[3] = 1.5f;
  EXPECT_EQ(faceover::host::layer_rule_violation(over), "alpha outside [0, 1] at pixel (3, 0)");
  ImageRGBA nan = ok;
  nan.at(0, 1)[2] = std::nanf("");
  EXPECT_EQ(faceover::host::layer_rule_violation(nan), "a non-finite value at pixel (0, 1)");
}
