// faceover/anim/perlin.h — Perlin gradient noise in one dimension.
//
// K. Perlin, "An image synthesizer" (SIGGRAPH 1985) and "Improving noise"
// (SIGGRAPH 2002): a random gradient at every integer lattice point, the two nearest
// gradients' linear ramps blended with the quintic fade 6t^5 − 15t^4 + 10t^3, so the
// signal and its first two derivatives are continuous. Written here because no
// Debian-packaged library provides it (paper §3.2.2 cites Perlin for idle life).
//
// Threading: const methods are safe to share. Deterministic for a given seed on every
// platform (own Fisher–Yates over std::mt19937, whose output is specified).
#pragma once

#include <array>
#include <cstdint>

namespace faceover::anim {

class PerlinNoise1D {
 public:
  explicit PerlinNoise1D(uint64_t seed);
  /// Noise at x (lattice spacing 1): continuous, C2, zero at integers, in [-1, 1].
  [[nodiscard]] double noise(double x) const;
  /// Sum of `octaves` octaves (frequency ×2, amplitude ×persistence each), divided by
  /// the sum of amplitudes so the result stays in [-1, 1].
  [[nodiscard]] double fractal(double x, int octaves, double persistence = 0.5) const;
  /// Bound on |d noise / dx| (for continuity bounds in tests and docs).
  static constexpr double kMaxSlope = 2.0 * (1.0 + 1.875 + 2.0);

 private:
  std::array<uint8_t, 512> perm_{};
  [[nodiscard]] double gradient(int lattice) const;
};

}  // namespace faceover::anim
