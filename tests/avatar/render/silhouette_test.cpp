// The silhouette band of the antialiasing coverage pass: adjacency across uv seams,
// and a band that antialiases the outline exactly as the whole mesh does.
#include "faceover/render/silhouette.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "faceover/render/renderer.h"
#include "faceover/support/error.h"

namespace faceover::render {
namespace {

// A UV sphere with a seam: the first and last meridians are distinct vertices at the
// same positions, as a textured head's are; a fan round each pole.
Mesh sphere(int rings, int segments) {
  Mesh m;
  auto add = [&](glm::vec3 p) {
    m.positions.push_back(p);
    m.normals.push_back(p);
    m.colours.emplace_back(0.8f, 0.5f, 0.3f, 1.0f);
    return static_cast<uint32_t>(m.positions.size() - 1);
  };
  const uint32_t north = add({0, 1, 0}), south = add({0, -1, 0});
  const uint32_t first = static_cast<uint32_t>(m.positions.size());
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      const float th = static_cast<float>(M_PI) * r / rings, ph = 2.0f * static_cast<float>(M_PI) * s / segments;
      const float cph = s == segments ? 1.0f : std::cos(ph), sph = s == segments ? 0.0f : std::sin(ph);  // same bits on the seam
      add({std::sin(th) * sph, std::cos(th), std::sin(th) * cph});
    }
  auto at = [&](int r, int s) { return first + static_cast<uint32_t>((r - 1) * (segments + 1) + s); };
  for (int s = 0; s < segments; ++s) {  // counter-clockwise seen from outside
    m.indices.insert(m.indices.end(), {north, at(1, s), at(1, s + 1)});
    m.indices.insert(m.indices.end(), {south, at(rings - 1, s + 1), at(rings - 1, s)});
  }
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s)
      m.indices.insert(m.indices.end(), {at(r, s), at(r + 1, s), at(r, s + 1), at(r, s + 1), at(r + 1, s), at(r + 1, s + 1)});
  return m;
}

TEST(Silhouette, AdjacencyPairsEdgesAcrossUvSeams) {
  const Mesh m = sphere(12, 16);
  const TriangleAdjacency adj = triangle_adjacency(m.positions, m.indices);
  ASSERT_EQ(adj.neighbours.size(), m.indices.size() / 3);
  int borders = 0;
  for (const auto& n : adj.neighbours)
    for (int32_t t : n) borders += t < 0 ? 1 : 0;
  EXPECT_EQ(borders, 0) << "a closed sphere has no border; the seam's edges pair";
  Mesh cut = m;  // without the north fan, its ring is a border
  cut.indices.erase(cut.indices.begin(), cut.indices.begin() + 3);
  const TriangleAdjacency open = triangle_adjacency(cut.positions, cut.indices);
  borders = 0;
  for (const auto& n : open.neighbours)
    for (int32_t t : n) borders += t < 0 ? 1 : 0;
  EXPECT_EQ(borders, 3) << "one triangle fewer leaves its three edges open";
  const auto& q = adj.neighbours[0];
  for (int32_t t : q) {
    if (t < 0) continue;
    bool back = false;
    for (int32_t u : adj.neighbours[static_cast<size_t>(t)]) back = back || u == 0;
    EXPECT_TRUE(back) << "adjacency is symmetric";
  }
  EXPECT_THROW(triangle_adjacency(m.positions, {0, 1}), Error);
}

TEST(Silhouette, TheBandAntialiasesTheOutlineAsTheWholeMeshDoes) {
  const Mesh m = sphere(48, 64);
  const TriangleAdjacency adj = triangle_adjacency(m.positions, m.indices);
  const Camera cam = Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 0.6f, 1.0f, 0.1f, 10.0f);
  const glm::mat4 model = glm::rotate(glm::mat4(1.0f), 0.4f, glm::vec3(1, 0.3f, 0));
  const std::vector<uint32_t> band = silhouette_band(m.positions, m.indices, adj, cam.projection * cam.view * model, {96, 96});
  const size_t tris = m.indices.size() / 3, band_tris = band.size() / 3;
  EXPECT_GT(band_tris, 0u);
  EXPECT_LT(band_tris, tris / 3) << "the band is a ring, far less than the front half";

  Renderer r(96, 96, TargetOptions{2, Antialiasing::Silhouette, Precision::Float32});
  DrawItem all;
  all.mesh = &m;
  all.model = model;
  all.shading = Shading::Unlit;
  all.blend = Blend::Opaque;
  all.cull_back_faces = true;
  DrawItem banded = all;
  banded.coverage_indices = &band;
  const ImageRGBA a = r.render({all}, cam);
  const ImageRGBA b = r.render({banded}, cam);
  int partial = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const PixelRGBA p = a.pixel(x, y), q = b.pixel(x, y);
      ASSERT_NEAR(p.a, q.a, 1e-6f) << x << "," << y;
      ASSERT_NEAR(p.r, q.r, 1e-6f) << x << "," << y;
      partial += p.a > 0.05f && p.a < 0.95f ? 1 : 0;
    }
  EXPECT_GT(partial, 100) << "the outline is antialiased";
}

}  // namespace
}  // namespace faceover::render
