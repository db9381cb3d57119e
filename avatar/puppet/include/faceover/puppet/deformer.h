// faceover/puppet/deformer.h — FAP-driven deformation of an avatar, once per tick.
//
//   faceover::model::AvatarPackage pkg = faceover::model::load_package(dir);
//   faceover::puppet::Deformer deformer(pkg.head, faceover::puppet::package_weights(pkg));
//   faceover::model::AvatarView view(renderer, deformer.posed());   // once
//   per tick:
//     deformer.deform(faceover::puppet::pose_from_frame(chain_frame, deformer.fapu()));
//     faceover::ImageRGBA layer = view.render(camera, placement, lighting);
//
// What deform() does, in head space (metres, MPEG-4 axes), then the head rotation:
//   - skin: p = p0 + J(p0) jaw(p0) + sum_j w_j (d_j - J_j jaw(q_j)) over the vertex's
//     controls (weights.h), where jaw(p) is the jaw's rigid displacement (below) and
//     J in [0, 1] how much of it a point takes: 1 on the lower lip, the chin and the
//     jaw's underside, 0 on the upper lip, across the mouth line beside the corners
//     over a band widening from the corner, fading to 0 down the throat (40 mm below
//     the mandible line, a parabola from 2.1 to the jaw angles 2.13/2.14), past the
//     jaw angles and behind the hinge.
//     So an opening jaw carries the whole lower face and the skin under it instead of
//     pulling the chin to a point and creasing the throat at the FDPs' hull, while the
//     FDPs still say where the lips go. An FDP the stream does not drive
//     (FacePose::undriven) rides on the jaw: its d_j is J_j jaw(q_j);
//   - eyelids close by the local lid gap (FAPs 19–22): the lids' rims follow the
//     closure of their centre FDP (3.1–3.4) as a fraction f of the neutral centre gap,
//     and a rim vertex at x moves f times the gap between the upper and lower rim at
//     that x, so a lid shuts across the whole eye at f = 1 instead of only near its
//     FDP (from the corners' own motion); the skin above (below) the rim takes the same
//     correction, tapering to none 10 mm from it; f_top + f_bottom is capped at 1, so
//     the rims meet and never cross;
//   - eyelids never pass through the eyeballs: a skin vertex near an eyeball is kept
//     at least min(its neutral distance, R + 0.5 mm) from the ball's centre, so a closing
//     lid slides over the ball;
//   - eyeballs are rigid and turn about their centres with FAPs 23–26;
//   - lower teeth and tongue move rigidly with the jaw: the rotation about the jaw
//     hinge (between the ears, at the ear FDPs' mean height and depth) that takes the
//     chin 2.1 along its displacement, plus the rest of that displacement as a
//     translation; the mouth cavity's floor follows the jaw, its roof stays;
//     upper teeth stay with the skull;
//   - head rotation (48–50, R = Ryaw Rpitch Rroll) about the top of the spine (FDP
//     7.1): fully above the chin, blended to none at the neck's cut edge (smoothstep
//     in y), so the neck bends instead of shearing;
//   - normals: the skin's recomputed (area-weighted, texture seams welded as in
//     model::compute_normals), the rigid parts' rotated.
// The posed head keeps the neutral's uvs, indices, texture and regions; only positions
// and normals change, in place (an AvatarView over posed() sees each tick's shape).
//
// Threading: one thread at a time per Deformer (deform() writes posed()); Deformers are
// independent. Errors: faceover::Error from the constructor when the weights do not
// fit the head or an FDP the deformation needs (2.1, 3.5, 3.6, 7.1, ears) is missing.
#pragma once

#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "faceover/model/head.h"
#include "faceover/mpeg4/fapu.h"
#include "faceover/puppet/pose.h"
#include "faceover/puppet/weights.h"

namespace faceover::puppet {

class Deformer {
 public:
  Deformer(const model::Head& neutral, PuppetryWeights weights);

  /// Poses the head; returns posed().
  const model::Head& deform(const FacePose& pose);
  /// Later deform() calls recompute the skin's normals at `skin_vertices` only (exact,
  /// as without this; the rest keep the neutral's): for a caller that draws a few of
  /// the skin's vertices (the plugin's live mesh). Positions are still posed
  /// everywhere: the normals need the neighbours'. An empty list lifts it. Throws
  /// faceover::Error naming a vertex the skin does not have.
  void only_skin_normals(const std::vector<uint32_t>& skin_vertices) { skin_normals_.only(skin_vertices); }
  /// Whether `part` only follows the head's rotation (the upper teeth, the eye sockets):
  /// the one rule the CPU path and the vertex-shader path (gpu_deformation.h) both pose by.
  static bool follows_skull_only(model::Part part) {
    return part == model::Part::UpperTeeth || part == model::Part::LeftEyeSocket || part == model::Part::RightEyeSocket;
  }
  /// The last posed head (the neutral before the first deform()).
  [[nodiscard]] const model::Head& posed() const { return posed_; }
  [[nodiscard]] const model::Head& neutral() const { return neutral_; }
  [[nodiscard]] const mpeg4::Fapu& fapu() const { return fapu_; }
  [[nodiscard]] const PuppetryWeights& weights() const { return weights_; }
  /// The pivot of the head rotation (FDP 7.1) and of the jaw, head space.
  [[nodiscard]] glm::vec3 spine_pivot() const { return spine_pivot_; }
  [[nodiscard]] glm::vec3 jaw_hinge() const { return jaw_hinge_; }
  /// How much of the head rotation skin vertex v takes (0 at the neck's cut, 1 above the chin).
  [[nodiscard]] float head_follow(size_t skin_vertex) const { return head_follow_[skin_vertex]; }

 private:
  /// One lid vertex's closure: where the rim is at its x and how much it follows it.
  struct LidVertex {
    uint32_t vertex;
    uint32_t rim_a, rim_b;  // the rim vertices either side of its x (skin indices)
    float rim_t;            // lerp between them
    float gap_m;            // the neutral gap between the upper and lower rim at its x
    float follow;           // 1 on the rim, tapering to 0 kLidTaper_m from it
    float across;           // 0 at the eye's corner of lower x, 1 at the other
  };
  struct Lid {
    int centre_fdp = -1;    // dense index of 3.1/3.2 (upper) or 3.3/3.4 (lower)
    float sign = -1;        // -1: the upper lid closes downwards, +1 the lower upwards
    std::vector<LidVertex> vertices;
  };
  struct EyeLids {
    Lid upper, lower;
    float centre_gap_m = 0;  // neutral y(3.1) - y(3.3) (IRISD)
    uint32_t corner_lo = 0, corner_hi = 0;  // the corners' skin vertices, by x
    float centre_t = 0.5f;   // where the centre FDPs are between them
  };
  void build_lids();

  /// The jaw's rigid motion this tick: p -> hinge + rotation (p - hinge) + shift.
  struct Jaw {
    glm::vec3 hinge{0.0f};
    glm::mat3 rotation{1.0f};
    glm::vec3 shift{0.0f};
    glm::vec3 operator()(glm::vec3 p) const { return hinge + rotation * (p - hinge) + shift; }
  };
  /// How far one eye's lids close this tick (see the header).
  struct LidClosure {
    float f[2] = {0, 0};           // upper, lower: fraction of the centre gap
    float tuck = 0;                // how far the shut upper rim tucks past the lower
    float shut = 0;                // f_upper + f_lower, 0..1
    float base_lo = 0, base_hi = 0;  // the corners' own y motion
  };
  [[nodiscard]] Jaw jaw_motion(const FacePose& pose) const;
  void control_displacements(const FacePose& pose, const Jaw& jaw, std::vector<glm::vec3>& control_d) const;
  /// Skin vertex v's displacement from the controls and the jaw field (step 2).
  [[nodiscard]] glm::vec3 skin_displacement(size_t v, const std::vector<glm::vec3>& control_d, const Jaw& jaw) const;
  [[nodiscard]] LidClosure lid_closure(int eye, const FacePose& pose, float corner_lo_dy, float corner_hi_dy) const;
  static float lid_target(const Lid& lid, const LidVertex& lv, const LidClosure& c, int which);
  static float tuck_share(const LidVertex& lv);
  static glm::quat head_rotation(const FacePose& pose);
  static glm::mat3 eye_turn(glm::vec2 yaw_pitch_rad);
  /// How much of the jaw's motion a mouth-cavity vertex takes (its floor 1, its roof 0).
  [[nodiscard]] float cavity_floor(glm::vec3 p0) const;
  friend class GpuDeformation;

  struct NearEye {
    uint32_t vertex;
    int eye;             // 0 left, 1 right
    float min_distance;  // metres from the eyeball centre, eye open
    float shut_distance; // the same with the eye shut (lids only; blended by closure)
  };
  model::Head neutral_;
  model::Head posed_;
  PuppetryWeights weights_;
  mpeg4::Fapu fapu_;
  std::vector<int> control_fdp_;       // per control: FDP dense index, -1 for an anchor
  std::vector<float> head_follow_;     // per skin vertex
  std::vector<float> jaw_follow_;      // J per skin vertex
  std::vector<float> control_jaw_;     // J per control (0 for anchors)
  std::vector<glm::vec3> control_neutral_;  // per control: its FDP's neutral position
  float jaw_follow_at(glm::vec3 p, model::SkinRegion region) const;
  std::vector<glm::vec3> mandible_;    // the jaw angles 2.14, 2.13 (x increasing)
  float mouth_y_ = 0, mouth_corner_x_ = 0;
  std::vector<NearEye> near_eye_;
  EyeLids lids_[2];
  std::vector<float> lid_rim_dy_;  // scratch of deform()
  std::vector<glm::vec3> control_d_;  // scratch of deform()
  // The skin's (welded at texture seams) and the mouth cavity's normals, re-shaded each
  // tick on both cores (model::VertexNormals).
  model::VertexNormals skin_normals_, cavity_normals_;
  glm::vec3 eye_centre_[2]{};
  float eye_radius_[2]{};
  glm::vec3 spine_pivot_{0.0f}, jaw_hinge_{0.0f}, chin_{0.0f};
  float cavity_mid_y_ = 0, cavity_half_height_ = 0;
};

}  // namespace faceover::puppet
