// What renderer.cpp and face_deform.cpp share (private to faceover::render): the
// fragment shaders, and the draw of a DeformedMesh inside Renderer::render_pixels.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "faceover/render/face_deform.h"

namespace faceover::render {

extern const char* const kFragmentShader;          // the lit, textured surface
extern const char* const kCoverageFragmentShader;  // the silhouette's coverage

/// The per-draw uniforms of the surface shader (only mvp for the coverage pass).
struct DrawUniforms {
  glm::mat4 mvp{1.0f};
  glm::mat3 normal_matrix{1.0f};
  bool textured = false, lit = false;
  glm::vec3 key_dir{0.0f}, key_colour{0.0f}, fill_dir{0.0f}, fill_colour{0.0f}, ambient{0.0f};
};

struct DeformDraw {
  /// Draws `mesh` posed by `state` with the current framebuffer, depth, cull and blend
  /// state and the texture bound to unit 0; `indices` (null: the mesh's own, uploaded
  /// once) are uploaded now. Leaves its own program and vertex array bound.
  static void draw(const DeformedMesh& mesh, const DeformState& state, const DrawUniforms& uniforms,
                   const std::vector<uint32_t>* indices, bool coverage);
};

}  // namespace faceover::render
