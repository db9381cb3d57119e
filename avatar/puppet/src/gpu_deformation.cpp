// The vertex-shader path: the Deformer's static data as per-vertex attributes, its
// per-tick steps as uniforms. See gpu_deformation.h.
#include "faceover/puppet/gpu_deformation.h"

#include <map>
#include <string>

#include "faceover/support/error.h"

namespace faceover::puppet {

using model::Part;

const char* deform_path_name(DeformPath path) {
  switch (path) {
    case DeformPath::Cpu: return "cpu";
    case DeformPath::Gpu: return "gpu";
  }
  return "?";
}

std::optional<DeformPath> parse_deform_path(std::string_view name) {
  if (name == "cpu") return DeformPath::Cpu;
  if (name == "gpu") return DeformPath::Gpu;
  return std::nullopt;
}

namespace {
render::DeformKind kind_of(Part part) {
  if (Deformer::follows_skull_only(part)) return render::DeformKind::Skull;
  switch (part) {
    case Part::Skin: return render::DeformKind::Skin;
    case Part::LeftEye: return render::DeformKind::LeftEye;
    case Part::RightEye: return render::DeformKind::RightEye;
    case Part::UpperTeeth:
    case Part::LeftEyeSocket:
    case Part::RightEyeSocket: break;  // Deformer::follows_skull_only, answered above
    case Part::LowerTeeth:
    case Part::Tongue: return render::DeformKind::Jaw;
    case Part::MouthCavity: return render::DeformKind::JawBlend;
  }
  throw Error("puppetry: no vertex-shader deformation for part " + std::to_string(static_cast<uint32_t>(part)));
}
}  // namespace

GpuDeformation::GpuDeformation(const Deformer& d, render::Renderer& renderer) : deformer_(d) {
  const model::Head& head = d.neutral();
  const size_t skin_n = head.part(Part::Skin).mesh.positions.size();
  std::map<uint32_t, int> slot_of;  // rim vertex -> slot
  auto slot = [&](uint32_t v) {
    auto [it, fresh] = slot_of.try_emplace(v, static_cast<int>(rim_vertex_.size()));
    if (fresh) rim_vertex_.push_back(v);
    return static_cast<float>(it->second);
  };
  for (const model::HeadPart& hp : head.parts) {
    render::DeformAttributes a;
    a.kind = kind_of(hp.part);
    const size_t n = hp.mesh.positions.size();
    if (a.kind == render::DeformKind::JawBlend) {
      a.jaw_follow.resize(n);
      for (size_t v = 0; v < n; ++v) a.jaw_follow[v] = d.cavity_floor(hp.mesh.positions[v]);
    }
    if (a.kind == render::DeformKind::Skin) {
      const PuppetryWeights& w = d.weights_;
      a.control.assign(n, {});
      a.weight.assign(n, {});
      for (size_t v = 0; v < n; ++v) {
        const uint32_t first = w.offsets[v], count = w.offsets[v + 1] - first;
        if (count > static_cast<uint32_t>(render::kDeformInfluences))
          throw Error("puppetry: skin vertex " + std::to_string(v) + " has " + std::to_string(count) +
                      " influences, the vertex shader takes " + std::to_string(render::kDeformInfluences));
        for (uint32_t k = 0; k < count; ++k) {
          a.control[v][k] = w.control[first + k];
          a.weight[v][k] = w.weight[first + k];
        }
      }
      a.jaw_follow = d.jaw_follow_;
      a.head_follow = d.head_follow_;
      a.lid.assign(n, glm::vec4(-1, 0, 0, 0));
      a.lid_shape.assign(n, glm::vec4(0.0f));
      a.eye_clamp.assign(n, glm::vec4(-1, 0, 0, 0));
      for (int eye = 0; eye < 2; ++eye) {
        const Deformer::EyeLids& el = d.lids_[eye];
        if (el.upper.vertices.empty() || el.lower.vertices.empty()) continue;
        for (int which = 0; which < 2; ++which)
          for (const Deformer::LidVertex& lv : (which == 0 ? el.upper : el.lower).vertices) {
            if (a.lid[lv.vertex].x >= 0)
              throw Error("puppetry: skin vertex " + std::to_string(lv.vertex) + " follows two lids");
            a.lid[lv.vertex] = {static_cast<float>(eye * 2 + which), slot(lv.rim_a), slot(lv.rim_b), lv.rim_t};
            a.lid_shape[lv.vertex] = {lv.gap_m, lv.follow, lv.across, Deformer::tuck_share(lv)};
          }
      }
      for (const Deformer::NearEye& ne : d.near_eye_) {
        if (a.eye_clamp[ne.vertex].x >= 0)
          throw Error("puppetry: skin vertex " + std::to_string(ne.vertex) + " is near both eyeballs");
        a.eye_clamp[ne.vertex] = {static_cast<float>(ne.eye), ne.min_distance, ne.shut_distance, 0.0f};
      }
      if (n != skin_n) throw Error("puppetry: skin vertex count changed");
    }
    meshes_.push_back(std::make_unique<render::DeformedMesh>(renderer, hp.mesh, a));
    attributes_.push_back(std::move(a));
  }
  if (d.weights_.controls.size() > static_cast<size_t>(render::kMaxDeformControls) ||
      rim_vertex_.size() > static_cast<size_t>(render::kMaxRimSlots))
    throw Error("puppetry: " + std::to_string(d.weights_.controls.size()) + " controls and " +
                std::to_string(rim_vertex_.size()) + " lid rim vertices do not fit the vertex shader's uniforms");
  update(FacePose{});
}

GpuDeformation::~GpuDeformation() = default;

const render::DeformState& GpuDeformation::update(const FacePose& pose) {
  const Deformer& d = deformer_;
  const Deformer::Jaw jaw = d.jaw_motion(pose);
  d.control_displacements(pose, jaw, control_d_);
  render::DeformState& s = state_;
  s.control_d = control_d_;
  // jaw(p) = rotation p + (hinge - rotation hinge + shift), as one affine map.
  s.jaw = glm::mat4(jaw.rotation);
  s.jaw[3] = glm::vec4(jaw.hinge - jaw.rotation * jaw.hinge + jaw.shift, 1.0f);
  s.rim_dy.resize(rim_vertex_.size());
  for (size_t k = 0; k < rim_vertex_.size(); ++k) s.rim_dy[k] = d.skin_displacement(rim_vertex_[k], control_d_, jaw).y;
  for (int eye = 0; eye < 2; ++eye) {
    const Deformer::EyeLids& el = d.lids_[eye];
    s.eye_centre[static_cast<size_t>(eye)] = d.eye_centre_[eye];
    s.eye_shut[static_cast<size_t>(eye)] = 0.0f;
    s.lid[static_cast<size_t>(eye * 2)] = s.lid[static_cast<size_t>(eye * 2 + 1)] = glm::vec4(0.0f);
    if (el.upper.vertices.empty() || el.lower.vertices.empty()) continue;
    const Deformer::LidClosure c = d.lid_closure(eye, pose, d.skin_displacement(el.corner_lo, control_d_, jaw).y,
                                                 d.skin_displacement(el.corner_hi, control_d_, jaw).y);
    s.eye_shut[static_cast<size_t>(eye)] = c.shut;
    s.lid[static_cast<size_t>(eye * 2)] = {c.base_lo, c.base_hi, el.upper.sign * c.f[0], c.tuck};
    s.lid[static_cast<size_t>(eye * 2 + 1)] = {c.base_lo, c.base_hi, el.lower.sign * c.f[1], 0.0f};
  }
  s.eye_turn[0] = Deformer::eye_turn(pose.left_eye_rad);
  s.eye_turn[1] = Deformer::eye_turn(pose.right_eye_rad);
  s.head = Deformer::head_rotation(pose);
  s.spine_pivot = d.spine_pivot();
  return s;
}

std::vector<render::DrawItem> GpuDeformation::draw_items(const model::AvatarView& view, const glm::mat4& model,
                                                         render::Shading shading) const {
  std::vector<render::DrawItem> items = view.draw_items(model, shading);
  if (items.size() != meshes_.size())
    throw Error("puppetry: the view draws " + std::to_string(items.size()) + " parts, the deformation has " +
                std::to_string(meshes_.size()));
  for (size_t k = 0; k < items.size(); ++k) {
    items[k].deformed = meshes_[k].get();
    items[k].deform_state = &state_;
  }
  return items;
}

std::vector<glm::vec3> GpuDeformation::posed_positions(size_t k) const { return meshes_.at(k)->pose_on_gpu(state_); }

}  // namespace faceover::puppet
