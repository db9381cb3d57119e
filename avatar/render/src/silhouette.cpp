#include "faceover/render/silhouette.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include "faceover/support/error.h"

namespace faceover::render {
namespace {

uint64_t edge_key(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 32) | b;
}

}  // namespace

TriangleAdjacency triangle_adjacency(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices) {
  if (indices.size() % 3 != 0) throw Error("silhouette: index count " + std::to_string(indices.size()) + " is not a multiple of 3");
  // One id per distinct position (exact bits): uv seams are not borders.
  std::unordered_map<std::string, uint32_t> by_position;
  std::vector<uint32_t> weld(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    std::string key(sizeof(glm::vec3), '\0');
    std::memcpy(key.data(), &positions[i], sizeof(glm::vec3));
    weld[i] = by_position.emplace(std::move(key), static_cast<uint32_t>(i)).first->second;
  }
  const size_t n = indices.size() / 3;
  TriangleAdjacency adj;
  adj.neighbours.assign(n, {-1, -1, -1});
  std::unordered_map<uint64_t, std::pair<int32_t, int>> open;  // edge -> first triangle, its edge
  open.reserve(n * 2);
  for (size_t t = 0; t < n; ++t)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = indices[3 * t + e], b = indices[3 * t + (e + 1) % 3];
      if (a >= positions.size() || b >= positions.size())
        throw Error("silhouette: index out of range (" + std::to_string(positions.size()) + " positions)");
      const uint64_t k = edge_key(weld[a], weld[b]);
      auto it = open.find(k);
      if (it == open.end()) {
        open.emplace(k, std::make_pair(static_cast<int32_t>(t), e));
      } else if (it->second.first >= 0) {
        adj.neighbours[t][e] = it->second.first;
        adj.neighbours[static_cast<size_t>(it->second.first)][it->second.second] = static_cast<int32_t>(t);
        it->second.first = -1;  // a third triangle on the edge stays unpaired (a border)
      }
    }
  return adj;
}

std::vector<uint32_t> silhouette_band(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                                      const TriangleAdjacency& adjacency, const glm::mat4& mvp, glm::ivec2 viewport_px,
                                      float reach_px) {
  const size_t n = indices.size() / 3;
  if (adjacency.neighbours.size() != n) throw Error("silhouette: the adjacency is of another index list");
  if (viewport_px.x < 1 || viewport_px.y < 1) throw Error("silhouette: empty viewport");
  // Vertices in viewport pixels (x right, y up, as NDC).
  std::vector<glm::vec2> px(positions.size());
  std::vector<uint8_t> behind(positions.size(), 0);
  for (size_t i = 0; i < positions.size(); ++i) {
    const glm::vec4 c = mvp * glm::vec4(positions[i], 1.0f);
    behind[i] = c.w <= 0 ? 1 : 0;
    px[i] = behind[i] ? glm::vec2(0.0f)
                      : glm::vec2((c.x / c.w + 1.0f) * 0.5f * static_cast<float>(viewport_px.x),
                                  (c.y / c.w + 1.0f) * 0.5f * static_cast<float>(viewport_px.y));
  }
  std::vector<uint8_t> front(n), in_band(n, 0);
  for (size_t t = 0; t < n; ++t) {
    const uint32_t a = indices[3 * t], b = indices[3 * t + 1], c = indices[3 * t + 2];
    if (behind[a] || behind[b] || behind[c]) {
      front[t] = 1;  // straddles the eye plane: let the rasteriser clip it
      in_band[t] = 1;
      continue;
    }
    const glm::vec2 u = px[b] - px[a], v = px[c] - px[a];
    front[t] = u.x * v.y - u.y * v.x > 0 ? 1 : 0;
  }
  // Cells of kCell pixels within reach of a silhouette edge (each edge walked in steps
  // of at most a pixel, every cell within reach of a step marked).
  constexpr float kCell = 2.0f;
  const int gw = static_cast<int>(std::ceil(static_cast<float>(viewport_px.x) / kCell)) + 1;
  const int gh = static_cast<int>(std::ceil(static_cast<float>(viewport_px.y) / kCell)) + 1;
  std::vector<uint8_t> near(static_cast<size_t>(gw) * gh, 0);
  const int r = static_cast<int>(std::ceil(reach_px / kCell));
  auto mark = [&](glm::vec2 p) {
    const int cx = static_cast<int>(std::floor(p.x / kCell)), cy = static_cast<int>(std::floor(p.y / kCell));
    for (int y = std::max(0, cy - r); y <= std::min(gh - 1, cy + r); ++y)
      for (int x = std::max(0, cx - r); x <= std::min(gw - 1, cx + r); ++x) near[static_cast<size_t>(y) * gw + x] = 1;
  };
  for (size_t t = 0; t < n; ++t) {
    if (!front[t] || in_band[t]) continue;
    for (int e = 0; e < 3; ++e) {
      const int32_t nb = adjacency.neighbours[t][e];
      if (nb >= 0 && front[static_cast<size_t>(nb)]) continue;
      const glm::vec2 a = px[indices[3 * t + e]], b = px[indices[3 * t + (e + 1) % 3]];
      const int steps = std::max(1, static_cast<int>(std::ceil(glm::length(b - a))));
      for (int k = 0; k <= steps; ++k) mark(a + (b - a) * (static_cast<float>(k) / static_cast<float>(steps)));
    }
  }
  std::vector<uint32_t> out;
  for (size_t t = 0; t < n; ++t) {
    bool take = in_band[t] != 0;
    if (!take && front[t]) {
      const glm::vec2 a = px[indices[3 * t]], b = px[indices[3 * t + 1]], c = px[indices[3 * t + 2]];
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}) / kCell)));
      const int x1 = std::min(gw - 1, static_cast<int>(std::floor(std::max({a.x, b.x, c.x}) / kCell)));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}) / kCell)));
      const int y1 = std::min(gh - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}) / kCell)));
      for (int y = y0; y <= y1 && !take; ++y)
        for (int x = x0; x <= x1 && !take; ++x) take = near[static_cast<size_t>(y) * gw + x] != 0;
    }
    if (take)
      out.insert(out.end(), indices.begin() + static_cast<std::ptrdiff_t>(3 * t),
                 indices.begin() + static_cast<std::ptrdiff_t>(3 * t + 3));
  }
  return out;
}

}  // namespace faceover::render
