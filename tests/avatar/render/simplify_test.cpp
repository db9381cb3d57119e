// render::simplify: fewer triangles over the same vertices, borders kept.
#include "faceover/render/simplify.h"

#include <cmath>
#include <map>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "faceover/support/error.h"

namespace faceover::render {
namespace {

// An open n x n grid of quads over [0,1]^2 with a gentle bump of `bump` height.
Mesh grid(int n, float bump) {
  Mesh m;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      const float u = static_cast<float>(x) / n, v = static_cast<float>(y) / n;
      m.positions.push_back({u, v, bump * std::sin(3.14159f * u) * std::sin(3.14159f * v)});
    }
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
    }
  return m;
}

// Vertices on edges used by one triangle only (the open border).
std::set<uint32_t> border_vertices(const std::vector<uint32_t>& indices) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (size_t t = 0; t < indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = indices[t + k], b = indices[t + (k + 1) % 3];
      if (a > b) std::swap(a, b);
      ++edges[{a, b}];
    }
  std::set<uint32_t> out;
  for (const auto& [e, count] : edges)
    if (count == 1) {
      out.insert(e.first);
      out.insert(e.second);
    }
  return out;
}

TEST(Simplify, ReachesTheTargetOnAGentleSurfaceAndKeepsTheBorder) {
  const Mesh m = grid(40, 0.02f);
  const SimplifyResult r = simplify(m, 0.25f, 0.01f, "grid");
  ASSERT_EQ(r.indices.size() % 3, 0u);
  EXPECT_LE(r.indices.size(), m.indices.size() / 4 + 3);
  EXPECT_GT(r.indices.size(), 0u);
  for (uint32_t i : r.indices) ASSERT_LT(i, m.positions.size());
  const std::set<uint32_t> before = border_vertices(m.indices), after = border_vertices(r.indices);
  EXPECT_EQ(after, before) << "the open border keeps every vertex (locked)";
  EXPECT_LE(r.error, 0.01f);
}

TEST(Simplify, TheErrorBoundStopsItBeforeTheTarget) {
  const Mesh m = grid(40, 0.2f);  // a tall bump: collapsing it costs shape
  const SimplifyResult tight = simplify(m, 0.05f, 1e-4f, "grid");
  const SimplifyResult loose = simplify(m, 0.05f, 0.05f, "grid");
  EXPECT_GT(tight.indices.size(), loose.indices.size()) << "a tight bound keeps more triangles";
  EXPECT_LE(tight.error, 1e-4f);
}

TEST(Simplify, RefusesBadArgumentsNamingTheMesh) {
  const Mesh m = grid(4, 0.0f);
  try {
    (void)simplify(m, 0.0f, 0.01f, "skin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("skin"), std::string::npos);
  }
  EXPECT_THROW((void)simplify(m, 0.5f, -1.0f, "skin"), Error);
  EXPECT_EQ(simplify(m, 1.0f, 0.01f, "skin").indices, m.indices);
}

}  // namespace
}  // namespace faceover::render
