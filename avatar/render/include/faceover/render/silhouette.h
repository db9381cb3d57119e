// faceover/render/silhouette.h — the triangles near a mesh's silhouette, for the
// coverage pass of Antialiasing::Silhouette (renderer.h): only the outline needs its
// samples counted, so the pass draws a thin band of triangles instead of the mesh.
//
// A silhouette edge is an edge of a front-facing triangle whose other triangle faces
// away or is missing (an open border: the neck's cut). Vertices at the same position
// are one vertex here (uv seams split them in the mesh), so a seam is not a border.
// The band is every front-facing triangle whose screen bounding box comes within
// `reach_px` of a silhouette edge (found on a grid of 2-pixel cells): near an outline
// the surface is seen edge-on and many thin rows of triangles can share a pixel, so the
// band is measured in pixels, not in rings of neighbours.
//
// Facing is OpenGL's: counter-clockwise in normalised device coordinates is front.
// Threading: free functions over immutable data. Errors: faceover::Error for an index
// out of range.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace faceover::render {

/// Per triangle of an index list, its three edge neighbours (-1: none), edges matched
/// by vertex position; computed once per mesh.
struct TriangleAdjacency {
  std::vector<std::array<int32_t, 3>> neighbours;  ///< [t][e]: across edge (v_e, v_e+1)
};
TriangleAdjacency triangle_adjacency(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);

/// The band of `indices` (three per triangle, `adjacency` from triangle_adjacency) near
/// the silhouette seen through `mvp` (model -> clip space) onto a `viewport_px` image,
/// as an index list.
std::vector<uint32_t> silhouette_band(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                                      const TriangleAdjacency& adjacency, const glm::mat4& mvp, glm::ivec2 viewport_px,
                                      float reach_px = 2.5f);

}  // namespace faceover::render
