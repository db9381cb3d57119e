// faceover/render/simplify.h — fewer triangles over the same vertices, for drawing a
// dense mesh where the rasteriser's per-triangle cost dominates (llvmpipe: the 90 000-
// triangle generic head costs more in triangle set-up than in pixels at broadcast sizes).
//
// meshoptimizer's edge-collapse simplifier (meshopt_simplify) picks a subset of the
// mesh's own vertices and returns new indices into the unchanged vertex arrays, so
// everything per vertex (puppetry weights, uvs, normals, the deformation) stays valid
// and the coarse mesh can be drawn from the dense mesh's positions every tick. Vertices
// on open borders (the lips' and eyelids' edges, the neck's cut) are locked, so
// openings keep their exact outline; uv seams (same position, different vertex) are
// respected by the simplifier.
//
// Threading: a free function. Errors: faceover::Error for a malformed mesh (naming it).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "faceover/render/renderer.h"

namespace faceover::render {

struct SimplifyResult {
  std::vector<uint32_t> indices;  ///< three per triangle, into the mesh's vertices
  float error = 0;                ///< the simplifier's deviation estimate, mesh units
};

/// Simplifies `mesh` towards `target_fraction` (0..1] of its triangles, never moving
/// the surface more than `max_error` (mesh units, e.g. metres) from the original; it
/// stops earlier when the bound is reached. `name` names the mesh in errors.
SimplifyResult simplify(const Mesh& mesh, float target_fraction, float max_error, const std::string& name);

}  // namespace faceover::render
