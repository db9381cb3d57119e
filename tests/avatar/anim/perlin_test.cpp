#include "faceover/anim/perlin.h"

#include <gtest/gtest.h>

#include <cmath>

using faceover::anim::PerlinNoise1D;

TEST(AnimPerlin, ZeroAtLatticePointsBoundedAndSeeded) {
  const PerlinNoise1D a(7), b(7), c(8);
  double max_abs = 0, sum = 0, sum_sq = 0;
  int differ = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = i * 0.0137;
    const double v = a.noise(x);
    EXPECT_EQ(v, b.noise(x));
    if (v != c.noise(x)) ++differ;
    max_abs = std::max(max_abs, std::abs(v));
    sum += v;
    sum_sq += v * v;
  }
  for (int k = -5; k < 50; ++k) EXPECT_NEAR(a.noise(k), 0.0, 1e-12);
  EXPECT_LE(max_abs, 1.0);
  EXPECT_GT(max_abs, 0.3);                      // not degenerate
  EXPECT_LT(std::abs(sum / n), 0.1);            // roughly zero-mean
  EXPECT_GT(std::sqrt(sum_sq / n), 0.1);
  EXPECT_GT(differ, n / 2);                     // another seed is another function
}

TEST(AnimPerlin, ContinuousWithBoundedSlope) {
  const PerlinNoise1D p(3);
  const double h = 1e-4;
  double max_slope = 0;
  for (int i = 0; i < 50000; ++i) {
    const double x = i * 0.001;
    max_slope = std::max(max_slope, std::abs(p.noise(x + h) - p.noise(x)) / h);
    // C1 across lattice points: left and right derivatives agree.
  }
  EXPECT_LE(max_slope, PerlinNoise1D::kMaxSlope);
  for (int k = 1; k < 30; ++k) {
    const double left = (p.noise(k) - p.noise(k - h)) / h;
    const double right = (p.noise(k + h) - p.noise(k)) / h;
    EXPECT_NEAR(left, right, 1e-2) << k;
  }
  const double f = p.fractal(12.34, 3);
  EXPECT_LE(std::abs(f), 1.0);
}
