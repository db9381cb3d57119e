// faceover/render/face_deform.h — the vertex-shader half of the face deformation: a
// mesh whose vertices the GPU poses every draw from static per-vertex data uploaded
// once and a small per-tick state set as uniforms (puppet::GpuDeformation fills both
// from a puppet::Deformer; deformer.h describes the deformation itself).
//
// Per skin vertex (DeformAttributes, static):
//   up to 8 (control index, weight) pairs; J, how much of the jaw's rigid motion it
//   takes; how much of the head rotation it takes (the neck blend); its lid (none, or
//   one of 4) with the two rim slots either side of it, the lerp between them, the
//   neutral lid gap, how much it follows the rim and where it lies across the eye; its
//   eyeball (none, left, right) with the least distances open and shut.
// Per tick (DeformState, uniforms):
//   each control's displacement (minus its jaw share), the jaw's affine map, each rim
//   slot's y displacement after the weights (the CPU evaluates the few rim vertices),
//   each lid's base, signed closure and tuck, the eyes' closure and turns, the head
//   rotation (quaternion) about the spine pivot.
// The shader then does, per vertex, what puppet::Deformer::deform does: skin from the
// controls and the jaw field, the lid correction, the eyeball clamp, the slerped head
// rotation; rigid parts (teeth, tongue, eyeballs) by their matrix; the mouth cavity's
// floor blended onto the jaw by a per-vertex weight. Normals are not recomputed from
// neighbours (a vertex shader has none): the rest normal is turned by the vertex's own
// rigid frame (the jaw rotation by J, then the head rotation by the neck blend); see
// docs/puppetry.md for what that leaves out and how much it shows.
//
// Ownership: a DeformedMesh owns its GL buffers in its Renderer's context; the Renderer
// must outlive it, and the DeformState a DrawItem points to must stay valid during
// render(). Threading: as the Renderer. Errors: faceover::Error naming the field at
// fault (attribute counts, indices out of range, too many controls or rim slots for
// the shader's uniform arrays).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "faceover/render/renderer.h"

namespace faceover::render {

/// Sizes of the shader's uniform arrays.
inline constexpr int kMaxDeformControls = 256;
inline constexpr int kMaxRimSlots = 256;
inline constexpr int kDeformInfluences = 8;

/// How the shader poses a mesh.
enum class DeformKind : uint32_t {
  Skin = 1,       ///< controls, jaw field, lids, eyeball clamp, blended head rotation
  Jaw = 2,        ///< rigid on the jaw (lower teeth, tongue), then the head
  JawBlend = 3,   ///< p0 blended onto the jaw by `jaw_follow` (the cavity's floor), then the head
  LeftEye = 4,    ///< turned about its centre by DeformState::eye_turn[0], then the head
  RightEye = 5,   ///< the same with eye_turn[1]
  Skull = 6,      ///< the head rotation only (upper teeth, eye sockets)
};

/// Static per-vertex data (every vector empty or one per neutral position; for kinds
/// other than Skin only `jaw_follow` is read, and only by JawBlend).
struct DeformAttributes {
  DeformKind kind = DeformKind::Skin;
  std::vector<std::array<uint16_t, kDeformInfluences>> control;  ///< unused slots: weight 0
  std::vector<std::array<float, kDeformInfluences>> weight;
  std::vector<float> jaw_follow;   ///< J in [0, 1]
  std::vector<float> head_follow;  ///< share of the head rotation, [0, 1]
  /// Lid: lid index 0..3 (eye * 2 + {0 upper, 1 lower}) or -1, rim slots a and b, lerp t.
  std::vector<glm::vec4> lid;
  /// (neutral lid gap m, follow, across, tuck share = min(1, gap / overlap)).
  std::vector<glm::vec4> lid_shape;
  /// (eye 0/1 or -1, least distance open m, least distance shut m, 0).
  std::vector<glm::vec4> eye_clamp;

  /// Throws faceover::Error naming `name` and the field when sizes disagree with
  /// `vertex_count` or an index is out of range.
  void validate(const std::string& name, size_t vertex_count) const;
};

/// One tick's uniforms, shared by every part of a head.
struct DeformState {
  std::vector<glm::vec3> control_d;  ///< per control, metres (at most kMaxDeformControls)
  std::vector<float> rim_dy;         ///< per rim slot, metres (at most kMaxRimSlots)
  glm::mat4 jaw{1.0f};               ///< the jaw's affine map, head space
  /// Per lid (eye * 2 + which): (base at the low-x corner, at the high-x corner, signed
  /// closure sign * f * 1, tuck m).
  std::array<glm::vec4, 4> lid{};
  std::array<glm::vec3, 2> eye_centre{};
  std::array<float, 2> eye_shut{};   ///< closure 0..1 per eye
  std::array<glm::mat3, 2> eye_turn{glm::mat3(1.0f), glm::mat3(1.0f)};
  glm::quat head{1, 0, 0, 0};        ///< head rotation about `spine_pivot`
  glm::vec3 spine_pivot{0.0f};
};

/// A mesh posed in the vertex shader: neutral positions, normals, uvs, indices and the
/// DeformAttributes uploaded once. Draw it through DrawItem::deformed (DrawItem::mesh
/// then names the neutral mesh, for validation and the texture's uvs).
class DeformedMesh {
 public:
  DeformedMesh(Renderer& renderer, const Mesh& neutral, const DeformAttributes& attributes);
  ~DeformedMesh();
  DeformedMesh(const DeformedMesh&) = delete;
  DeformedMesh& operator=(const DeformedMesh&) = delete;

  [[nodiscard]] DeformKind kind() const;
  [[nodiscard]] size_t vertex_count() const;

  /// The shader's posed positions (head space, before DrawItem::model) for `state`,
  /// read back by transform feedback: what the tests hold to the CPU deformer's.
  [[nodiscard]] std::vector<glm::vec3> pose_on_gpu(const DeformState& state) const;

  struct Gl;

 private:
  Renderer& renderer_;
  DeformKind kind_;
  size_t vertex_count_;
  std::unique_ptr<Gl> gl_;
  friend struct DeformDraw;
};

}  // namespace faceover::render
