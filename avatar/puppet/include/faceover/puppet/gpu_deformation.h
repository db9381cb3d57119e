// faceover/puppet/gpu_deformation.h — the vertex-shader path of the deformation: the
// same pose as Deformer::deform, computed per vertex on the GPU (render/face_deform.h).
//
//   puppet::Deformer deformer(head, weights);            // the static data's source
//   model::AvatarView view(renderer, deformer.posed());  // texture, draw items
//   puppet::GpuDeformation gpu(deformer, renderer);      // uploads every part once
//   per tick:
//     gpu.update(pose);                                  // a few hundred floats
//     renderer.render(gpu.draw_items(view, model), camera, clear, lighting);
//
// What stays on the CPU per tick: the jaw's motion, each control's displacement, each
// lid's closure and the y displacement of the lid rims' few vertices (the shader's lid
// step needs the rim as the weights moved it, and a vertex shader cannot read another
// vertex). Everything per vertex — the weights, the jaw field, the lid correction, the
// eyeball clamp, the rigid parts, the cavity's floor, the neck-blended head rotation —
// is the shader's. Normals: the rest normal turned by the vertex's rigid frame (J x the
// jaw rotation, then the head rotation's share), not recomputed from the deformed
// neighbours as the CPU does; docs/puppetry.md measures what that changes in the image.
// The Deformer's posed() head is not updated by this path (its FDP positions neither).
//
// Which path is the default (DeformPath, kDefaultDeformPath) is measured in
// docs/performance.md "Puppetry and avatar render".
//
// Ownership: keeps references to the Deformer and the Renderer (both must outlive it);
// owns the GL buffers. Threading: as the Renderer. Errors: faceover::Error.
#pragma once

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "faceover/model/view.h"
#include "faceover/puppet/deformer.h"
#include "faceover/render/face_deform.h"

namespace faceover::puppet {

enum class DeformPath : uint32_t {
  Cpu = 1,  ///< Deformer::deform, positions and normals uploaded every draw
  Gpu = 2,  ///< GpuDeformation: static buffers, per-tick uniforms, vertex shader
};
/// "cpu", "gpu".
const char* deform_path_name(DeformPath path);
/// The inverse; nullopt for an unknown name.
std::optional<DeformPath> parse_deform_path(std::string_view name);
/// The path used when none is asked for (docs/puppetry.md says why).
inline constexpr DeformPath kDefaultDeformPath = DeformPath::Cpu;

class GpuDeformation {
 public:
  GpuDeformation(const Deformer& deformer, render::Renderer& renderer);
  ~GpuDeformation();
  GpuDeformation(const GpuDeformation&) = delete;
  GpuDeformation& operator=(const GpuDeformation&) = delete;

  /// This tick's uniforms from `pose`; returns them.
  const render::DeformState& update(const FacePose& pose);
  [[nodiscard]] const render::DeformState& state() const { return state_; }
  /// `view`'s draw items (a view over deformer.posed() or the neutral head) drawn
  /// through the shader with state().
  [[nodiscard]] std::vector<render::DrawItem> draw_items(const model::AvatarView& view,
                                                         const glm::mat4& model = glm::mat4(1.0f),
                                                         render::Shading shading = render::Shading::Lambert) const;
  /// The shader's posed positions of part `k` (the head's parts order), by transform
  /// feedback: for tests.
  [[nodiscard]] std::vector<glm::vec3> posed_positions(size_t k) const;
  /// The static per-vertex data of part `k` (for tests and the docs).
  [[nodiscard]] const render::DeformAttributes& attributes(size_t k) const { return attributes_[k]; }

 private:
  const Deformer& deformer_;
  std::vector<render::DeformAttributes> attributes_;
  std::vector<std::unique_ptr<render::DeformedMesh>> meshes_;
  std::vector<uint32_t> rim_vertex_;  // per rim slot, its skin vertex
  render::DeformState state_;
  std::vector<glm::vec3> control_d_;
};

}  // namespace faceover::puppet
