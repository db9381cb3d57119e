#include "faceover/anim/perlin.h"

#include <cmath>
#include <random>

namespace faceover::anim {

PerlinNoise1D::PerlinNoise1D(uint64_t seed) {
  std::array<uint8_t, 256> p{};
  for (int i = 0; i < 256; ++i) p[static_cast<size_t>(i)] = static_cast<uint8_t>(i);
  std::mt19937 rng(static_cast<uint32_t>(seed ^ (seed >> 32)));
  for (int i = 255; i > 0; --i) {
    const auto j = static_cast<size_t>(rng() % static_cast<uint32_t>(i + 1));
    std::swap(p[static_cast<size_t>(i)], p[j]);
  }
  for (size_t i = 0; i < 512; ++i) perm_[i] = p[i & 255];
}

double PerlinNoise1D::gradient(int lattice) const {
  // 16 evenly spaced gradients in [-1, 1] excluding 0, picked by the hash.
  const uint8_t h = perm_[static_cast<size_t>(lattice & 255)];
  const int k = h & 15;
  return k < 8 ? (k + 1) / 8.0 : -(k - 7) / 8.0;
}

double PerlinNoise1D::noise(double x) const {
  const double fl = std::floor(x);
  const auto lattice = static_cast<int64_t>(fl);  // the permutation repeats every 256 cells
  const int i = static_cast<int>(lattice & 255);
  const int j = static_cast<int>((lattice + 1) & 255);
  const double t = x - fl;
  const double fade = t * t * t * (t * (t * 6 - 15) + 10);
  const double a = gradient(i) * t;
  const double b = gradient(j) * (t - 1);
  // In 1-D the blend of the two ramps peaks at |0.5|; scale to [-1, 1].
  return 2.0 * (a + fade * (b - a));
}

double PerlinNoise1D::fractal(double x, int octaves, double persistence) const {
  double sum = 0, amp = 1, norm = 0, f = 1;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * noise(x * f + 17.23 * o);
    norm += amp;
    amp *= persistence;
    f *= 2;
  }
  return norm > 0 ? sum / norm : 0;
}

}  // namespace faceover::anim
