// FAP-driven deformation; the steps are described in the header.
#include "faceover/puppet/deformer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>
#include <opencv2/core.hpp>

#include "faceover/support/error.h"

namespace faceover::puppet {
namespace {

using model::Part;

constexpr float kLidClearance_m = 0.0005f;  // a closing lid stays this far outside the eyeball
constexpr float kNearEye_m = 0.006f;        // skin within R + this of an eyeball is checked
constexpr float kJawBelowMouth_m = 0.008f;  // beside the mouth, J rises across its line over twice this
constexpr float kJawThroat_m = 0.040f;      // and falls to 0 this far below the mandible line
constexpr float kJawSide_m = 0.015f;        // and past the jaw angles
constexpr float kLidTaper_m = 0.010f;       // a lid's closure fades out this far from its rim
constexpr float kLidOverlap_m = 0.0004f;    // how far a shut upper lid tucks past the lower
constexpr float kShutLidClearance_m = 0.0010f;  // a shut lid's least distance outside the ball

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

const model::FdpLocation& require_fdp(const model::Head& head, const char* id) {
  const auto it = head.fdps.find(id);
  if (it == head.fdps.end()) throw Error(std::string("puppetry: the head has no FDP ") + id);
  return it->second;
}

glm::quat rotation_yaw_pitch_roll(glm::vec3 pitch_yaw_roll) {
  const glm::quat pitch = glm::angleAxis(pitch_yaw_roll.x, glm::vec3(1, 0, 0));
  const glm::quat yaw = glm::angleAxis(pitch_yaw_roll.y, glm::vec3(0, 1, 0));
  const glm::quat roll = glm::angleAxis(pitch_yaw_roll.z, glm::vec3(0, 0, 1));
  return yaw * pitch * roll;
}

glm::vec3 centroid(const std::vector<glm::vec3>& points) {
  glm::dvec3 sum(0.0);
  for (const auto& p : points) sum += glm::dvec3(p);
  return glm::vec3(sum / static_cast<double>(points.size()));
}

}  // namespace

Deformer::Deformer(const model::Head& neutral, PuppetryWeights weights)
    : neutral_(neutral), posed_(neutral), weights_(std::move(weights)) {
  const auto& skin = neutral_.part(Part::Skin).mesh;
  weights_.validate("puppetry weights");
  if (weights_.vertex_count() != skin.positions.size())
    throw Error("puppetry: weights for " + std::to_string(weights_.vertex_count()) + " skin vertices, the head has " +
                std::to_string(skin.positions.size()));
  fapu_ = avatar_fapu(neutral_);
  for (const auto& c : weights_.controls) control_fdp_.push_back(c.fdp ? c.fdp->dense_index() : -1);

  spine_pivot_ = require_fdp(neutral_, "7.1").position;
  chin_ = require_fdp(neutral_, "2.1").position;
  glm::vec3 ears(0.0f);
  for (const char* id : {"10.1", "10.2", "10.3", "10.4", "10.5", "10.6"}) ears += require_fdp(neutral_, id).position;
  jaw_hinge_ = glm::vec3(0.0f, ears.y / 6.0f, ears.z / 6.0f);

  // How much of the jaw's motion each skin vertex and each control takes.
  for (const char* id : {"2.14", "2.13"}) mandible_.push_back(require_fdp(neutral_, id).position);
  std::sort(mandible_.begin(), mandible_.end(), [](glm::vec3 a, glm::vec3 b) { return a.x < b.x; });
  mouth_y_ = 0.5f * (require_fdp(neutral_, "8.3").position.y + require_fdp(neutral_, "8.4").position.y);
  mouth_corner_x_ = 0.5f * (std::abs(require_fdp(neutral_, "8.3").position.x) + std::abs(require_fdp(neutral_, "8.4").position.x));
  jaw_follow_.resize(skin.positions.size());
  for (size_t v = 0; v < skin.positions.size(); ++v) jaw_follow_[v] = jaw_follow_at(skin.positions[v], neutral_.skin_regions[v]);
  for (const auto& c : weights_.controls) {
    const model::FdpLocation* loc = nullptr;
    if (c.fdp)
      if (auto it = neutral_.fdps.find(c.fdp->to_string()); it != neutral_.fdps.end()) loc = &it->second;
    control_neutral_.push_back(loc ? loc->position : glm::vec3(0.0f));
    control_jaw_.push_back(loc && loc->part == Part::Skin ? jaw_follow_[static_cast<size_t>(loc->vertex)] : 0.0f);
  }

  // The neck bends: none of the head rotation at the cut edge, all of it just under the chin.
  const float span = chin_.y - neutral_.y_min;
  const float follow_lo = neutral_.y_min + 0.1f * span, follow_hi = chin_.y - 0.1f * span;
  head_follow_.resize(skin.positions.size());
  for (size_t v = 0; v < skin.positions.size(); ++v) head_follow_[v] = smoothstep(follow_lo, follow_hi, skin.positions[v].y);

  for (int eye = 0; eye < 2; ++eye) {
    const auto& ball = neutral_.part(eye == 0 ? Part::LeftEye : Part::RightEye).mesh.positions;
    eye_centre_[eye] = centroid(ball);
    float radius = 0;
    for (const auto& p : ball) radius += glm::distance(p, eye_centre_[eye]);
    eye_radius_[eye] = radius / static_cast<float>(ball.size());
    for (size_t v = 0; v < skin.positions.size(); ++v) {
      const float d = glm::distance(skin.positions[v], eye_centre_[eye]);
      if (d < eye_radius_[eye] + kNearEye_m && skin.positions[v].z > eye_centre_[eye].z) {
        // A lid keeps its own neutral clearance, and as it shuts it is lifted to at
        // least kShutLidClearance_m: a shut lid's triangles are chords of several mm
        // over the ball (a 4 mm chord sags 0.16 mm), and the lid's inner wall sits
        // closer to the ball than its rim.
        const bool lid = neutral_.skin_regions[v] == model::SkinRegion::UpperEyelid ||
                         neutral_.skin_regions[v] == model::SkinRegion::LowerEyelid;
        const float min_distance = lid ? d : std::min(d, eye_radius_[eye] + kLidClearance_m);
        near_eye_.push_back({static_cast<uint32_t>(v), eye, min_distance,
                             lid ? std::max(d, eye_radius_[eye] + kShutLidClearance_m) : min_distance});
      }
    }
  }
  const auto& cavity = neutral_.part(Part::MouthCavity).mesh.positions;
  float lo = 1e9f, hi = -1e9f;
  for (const auto& p : cavity) {
    lo = std::min(lo, p.y);
    hi = std::max(hi, p.y);
  }
  cavity_mid_y_ = 0.5f * (lo + hi);
  cavity_half_height_ = 0.5f * (hi - lo);
  skin_normals_ = model::VertexNormals(skin, true);
  cavity_normals_ = model::VertexNormals(neutral.part(Part::MouthCavity).mesh, false);
  build_lids();
}

float Deformer::jaw_follow_at(glm::vec3 p, model::SkinRegion region) const {
  if (region == model::SkinRegion::UpperLip || region == model::SkinRegion::UpperEyelid ||
      region == model::SkinRegion::LowerEyelid)
    return 0.0f;
  // The lower lip rides on the jaw, the upper lip stays with the skull; beyond the
  // mouth's corners the cheek blends across the mouth line over a band that widens
  // from nothing at the corner.
  float below_mouth = 1.0f;
  if (region != model::SkinRegion::LowerLip) {
    const float band = 0.0002f + kJawBelowMouth_m * smoothstep(mouth_corner_x_, mouth_corner_x_ + 0.012f, std::abs(p.x));
    below_mouth = smoothstep(mouth_y_ + band, mouth_y_ - band, p.y);
  }
  // The mandible line's height at x: a parabola from the chin (2.1) to the jaw angles
  // (2.13/2.14), flat beyond them; smooth, so the jaw's edge has no kink at an FDP.
  const float angle_x = 0.5f * (mandible_.back().x - mandible_.front().x);
  const float angle_y = 0.5f * (mandible_.back().y + mandible_.front().y);
  const float u = std::min(std::abs(p.x) / angle_x, 1.0f);
  const float line_y = chin_.y + (angle_y - chin_.y) * u * u;
  const float above_throat = 1.0f - smoothstep(0.0f, kJawThroat_m, line_y - p.y);
  const float inside_angles = 1.0f - smoothstep(angle_x, angle_x + kJawSide_m, std::abs(p.x));
  const float in_front = smoothstep(jaw_hinge_.z, mandible_.back().z + 0.01f, p.z);
  return below_mouth * above_throat * inside_angles * in_front;
}

// The rims are the lid-labelled skin vertices on the eye openings' border edges (edges
// of one triangle only), closed at both ends by the eye-corner FDPs' vertices (where
// the gap is zero). Every skin vertex over an eyeball within kLidTaper_m of a rim (the
// lid and the skin beyond it, but not the other lid) follows that rim's closure,
// tapering from 1 on the rim to 0: spread over several rows, the stretch of a closing
// lid never makes a chord long enough to cut the ball.
void Deformer::build_lids() {
  const auto& skin = neutral_.part(Part::Skin).mesh;
  const auto& regions = neutral_.skin_regions;
  std::map<std::pair<uint32_t, uint32_t>, int> edge_use;
  for (size_t t = 0; t + 2 < skin.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = skin.indices[t + static_cast<size_t>(k)], b = skin.indices[t + static_cast<size_t>((k + 1) % 3)];
      if (a > b) std::swap(a, b);
      ++edge_use[{a, b}];
    }
  std::vector<uint8_t> on_border(skin.positions.size(), 0);
  for (const auto& [edge, n] : edge_use)
    if (n == 1) on_border[edge.first] = on_border[edge.second] = 1;
  auto eye_of = [&](glm::vec3 p) { return std::abs(p.x - eye_centre_[0].x) < std::abs(p.x - eye_centre_[1].x) ? 0 : 1; };
  auto skin_vertex_of = [&](const char* id) -> int {
    const auto& loc = require_fdp(neutral_, id);
    return loc.part == Part::Skin ? loc.vertex : -1;
  };
  for (int eye = 0; eye < 2; ++eye) {
    const char* top = eye == 0 ? "3.1" : "3.2";
    const char* bottom = eye == 0 ? "3.3" : "3.4";
    const int corner_a = skin_vertex_of(eye == 0 ? "3.7" : "3.8"), corner_b = skin_vertex_of(eye == 0 ? "3.11" : "3.12");
    EyeLids& el = lids_[eye];
    el.centre_gap_m = require_fdp(neutral_, top).position.y - require_fdp(neutral_, bottom).position.y;
    el.upper.centre_fdp = mpeg4::FdpId::parse(top).dense_index();
    el.lower.centre_fdp = mpeg4::FdpId::parse(bottom).dense_index();
    el.upper.sign = -1;
    el.lower.sign = +1;
    std::vector<uint32_t> rim[2];  // 0 upper, 1 lower; sorted by x, corners at the ends
    for (size_t v = 0; v < skin.positions.size(); ++v) {
      const glm::vec3 p = skin.positions[v];
      if (!on_border[v] || eye_of(p) != eye || p.z <= eye_centre_[eye].z ||
          glm::distance(p, eye_centre_[eye]) > eye_radius_[eye] + kNearEye_m)
        continue;
      if (regions[v] == model::SkinRegion::UpperEyelid) rim[0].push_back(static_cast<uint32_t>(v));
      if (regions[v] == model::SkinRegion::LowerEyelid) rim[1].push_back(static_cast<uint32_t>(v));
    }
    if (el.centre_gap_m <= 0 || corner_a < 0 || corner_b < 0 || rim[0].empty() || rim[1].empty()) continue;  // no lids to close
    auto by_x = [&](uint32_t a, uint32_t b) { return skin.positions[a].x < skin.positions[b].x; };
    for (auto& r : rim) {
      r.push_back(static_cast<uint32_t>(corner_a));
      r.push_back(static_cast<uint32_t>(corner_b));
      std::sort(r.begin(), r.end(), by_x);
    }
    const float x_lo = skin.positions[rim[0].front()].x, x_hi = skin.positions[rim[0].back()].x;
    el.corner_lo = rim[0].front();
    el.corner_hi = rim[0].back();
    // The rim of lid `which` at x: the two vertices either side and the lerp.
    auto locate = [&](int which, float x) {
      const auto& r = rim[which];
      size_t i = 0;
      while (i + 2 < r.size() && skin.positions[r[i + 1]].x < x) ++i;
      const float x0 = skin.positions[r[i]].x, x1 = skin.positions[r[i + 1]].x;
      const float t = x1 > x0 ? std::clamp((x - x0) / (x1 - x0), 0.0f, 1.0f) : 0.0f;
      return std::tuple{r[i], r[i + 1], t};
    };
    auto rim_y = [&](int which, float x) {
      const auto [a, b, t] = locate(which, x);
      return glm::mix(skin.positions[a].y, skin.positions[b].y, t);
    };
    el.centre_t = std::clamp((require_fdp(neutral_, top).position.x - x_lo) / (x_hi - x_lo), 0.0f, 1.0f);
    for (int which = 0; which < 2; ++which) {
      Lid& lid = which == 0 ? el.upper : el.lower;
      const auto other = which == 0 ? model::SkinRegion::LowerEyelid : model::SkinRegion::UpperEyelid;
      for (size_t v = 0; v < skin.positions.size(); ++v) {
        const glm::vec3 p = skin.positions[v];
        if (regions[v] == other || regions[v] == model::SkinRegion::UpperLip || regions[v] == model::SkinRegion::LowerLip) continue;
        if (eye_of(p) != eye || p.z <= eye_centre_[eye].z || p.x <= x_lo || p.x >= x_hi) continue;
        const float h = (which == 0 ? 1.0f : -1.0f) * (p.y - rim_y(which, p.x));
        if (h < -1e-5f || h >= kLidTaper_m) continue;
        const auto [a, b, t] = locate(which, p.x);
        const float gap = std::max(0.0f, rim_y(0, p.x) - rim_y(1, p.x));
        lid.vertices.push_back({static_cast<uint32_t>(v), a, b, t, gap, 1.0f - smoothstep(0.0f, kLidTaper_m, std::max(h, 0.0f)),
                                (p.x - x_lo) / (x_hi - x_lo)});
      }
    }
  }
}

Deformer::Jaw Deformer::jaw_motion(const FacePose& pose) const {
  // The rotation about the hinge taking the chin along its displacement, plus the rest
  // of that displacement as a translation.
  const glm::vec3 chin_d = pose.fdp_displacement_m[static_cast<size_t>(mpeg4::FdpId::parse("2.1").dense_index())];
  const glm::vec2 from(chin_.y - jaw_hinge_.y, chin_.z - jaw_hinge_.z);
  const glm::vec2 to(chin_.y + chin_d.y - jaw_hinge_.y, chin_.z + chin_d.z - jaw_hinge_.z);
  const float jaw_angle = std::atan2(to.y, to.x) - std::atan2(from.y, from.x);
  Jaw j;
  j.hinge = jaw_hinge_;
  j.rotation = glm::mat3(glm::rotate(glm::mat4(1.0f), jaw_angle, glm::vec3(1, 0, 0)));
  j.shift = chin_ + chin_d - (jaw_hinge_ + j.rotation * (chin_ - jaw_hinge_));
  return j;
}

void Deformer::control_displacements(const FacePose& pose, const Jaw& jaw, std::vector<glm::vec3>& control_d) const {
  control_d.assign(weights_.controls.size(), glm::vec3(0.0f));
  for (size_t c = 0; c < control_d.size(); ++c) {
    if (control_fdp_[c] < 0) continue;
    const glm::vec3 on_jaw = control_jaw_[c] * (jaw(control_neutral_[c]) - control_neutral_[c]);
    control_d[c] = pose.undriven.test(static_cast<size_t>(control_fdp_[c]))
                       ? glm::vec3(0.0f)
                       : pose.fdp_displacement_m[static_cast<size_t>(control_fdp_[c])] - on_jaw;
  }
}

glm::vec3 Deformer::skin_displacement(size_t v, const std::vector<glm::vec3>& control_d, const Jaw& jaw) const {
  const glm::vec3 p0 = neutral_.part(Part::Skin).mesh.positions[v];
  glm::vec3 d = jaw_follow_[v] > 0.0f ? jaw_follow_[v] * (jaw(p0) - p0) : glm::vec3(0.0f);
  for (uint32_t k = weights_.offsets[v]; k < weights_.offsets[v + 1]; ++k) d += weights_.weight[k] * control_d[weights_.control[k]];
  return d;
}

Deformer::LidClosure Deformer::lid_closure(int eye, const FacePose& pose, float corner_lo_dy, float corner_hi_dy) const {
  const EyeLids& el = lids_[eye];
  LidClosure c;
  // The corners' own motion (a smile, a squint) is the base the lids close from.
  c.base_lo = corner_lo_dy;
  c.base_hi = corner_hi_dy;
  const float base_centre = glm::mix(c.base_lo, c.base_hi, el.centre_t);
  for (int which = 0; which < 2; ++which) {
    const Lid& lid = which == 0 ? el.upper : el.lower;
    const float dy = pose.fdp_displacement_m[static_cast<size_t>(lid.centre_fdp)].y - base_centre;
    c.f[which] = std::clamp(lid.sign * dy / el.centre_gap_m, -1.0f, 1.0f);
  }
  if (c.f[0] + c.f[1] > 1.0f) {  // the rims meet, never cross
    const float scale = 1.0f / (c.f[0] + c.f[1]);
    c.f[0] *= scale;
    c.f[1] *= scale;
  }
  // Shut, the upper rim tucks kLidOverlap_m past the lower one: the two rims are
  // sampled at different x, so meeting exactly would leave hairline cracks.
  c.tuck = kLidOverlap_m * smoothstep(0.9f, 1.0f, c.f[0] + c.f[1]);
  c.shut = std::clamp(c.f[0] + c.f[1], 0.0f, 1.0f);
  return c;
}

float Deformer::lid_target(const Lid& lid, const LidVertex& lv, const LidClosure& c, int which) {
  return glm::mix(c.base_lo, c.base_hi, lv.across) + lid.sign * c.f[which] * lv.gap_m -
         (which == 0 ? c.tuck : 0.0f) * tuck_share(lv);
}

float Deformer::tuck_share(const LidVertex& lv) { return std::min(1.0f, lv.gap_m / kLidOverlap_m); }

glm::mat3 Deformer::eye_turn(glm::vec2 yaw_pitch_rad) {
  return glm::mat3_cast(glm::angleAxis(yaw_pitch_rad.x, glm::vec3(0, 1, 0)) * glm::angleAxis(yaw_pitch_rad.y, glm::vec3(1, 0, 0)));
}

float Deformer::cavity_floor(glm::vec3 p0) const {
  return smoothstep(cavity_mid_y_ + 0.5f * cavity_half_height_, cavity_mid_y_ - 0.5f * cavity_half_height_, p0.y);
}

glm::quat Deformer::head_rotation(const FacePose& pose) { return rotation_yaw_pitch_roll(pose.head_rotation_rad); }

const model::Head& Deformer::deform(const FacePose& pose) {
  // 1. The jaw.
  const Jaw jaw = jaw_motion(pose);
  // 2. Skin from the controls, on the jaw where J says.
  control_displacements(pose, jaw, control_d_);
  const auto& skin0 = neutral_.part(Part::Skin).mesh.positions;
  auto& skin = posed_.part(Part::Skin).mesh;
  cv::parallel_for_(cv::Range(0, static_cast<int>(skin0.size())), [&](const cv::Range& r) {
    for (int v = r.start; v < r.end; ++v) skin.positions[v] = skin0[v] + skin_displacement(static_cast<size_t>(v), control_d_, jaw);
  });
  // 3. Lids close by the local gap (see the header), then slide over the eyeballs,
  // never through them.
  float shut[2] = {0.0f, 0.0f};  // per eye, how far its lids are closed (0..1)
  for (int eye = 0; eye < 2; ++eye) {
    const EyeLids& el = lids_[eye];
    if (el.upper.vertices.empty() || el.lower.vertices.empty()) continue;
    const LidClosure c = lid_closure(eye, pose, skin.positions[el.corner_lo].y - skin0[el.corner_lo].y,
                                     skin.positions[el.corner_hi].y - skin0[el.corner_hi].y);
    shut[eye] = c.shut;
    for (int which = 0; which < 2; ++which) {
      const Lid& lid = which == 0 ? el.upper : el.lower;
      // All corrections from the rim as the weights left it, then applied.
      lid_rim_dy_.resize(lid.vertices.size());
      for (size_t i = 0; i < lid.vertices.size(); ++i) {
        const LidVertex& lv = lid.vertices[i];
        const float rim_dy = glm::mix(skin.positions[lv.rim_a].y - skin0[lv.rim_a].y, skin.positions[lv.rim_b].y - skin0[lv.rim_b].y, lv.rim_t);
        lid_rim_dy_[i] = lv.follow * (lid_target(lid, lv, c, which) - rim_dy);
      }
      for (size_t i = 0; i < lid.vertices.size(); ++i) skin.positions[lid.vertices[i].vertex].y += lid_rim_dy_[i];
    }
  }
  for (const NearEye& n : near_eye_) {
    glm::vec3& p = skin.positions[n.vertex];
    const glm::vec3 out = p - eye_centre_[n.eye];
    const float d = glm::length(out);
    const float least = glm::mix(n.min_distance, n.shut_distance, shut[n.eye]);
    if (d < least && d > 1e-9f) p = eye_centre_[n.eye] + out * (least / d);
  }
  // 4. Teeth and tongue on the jaw.
  for (Part part : {Part::LowerTeeth, Part::Tongue}) {
    const auto& m0 = neutral_.part(part).mesh;
    auto& m = posed_.part(part).mesh;
    for (size_t v = 0; v < m0.positions.size(); ++v) {
      m.positions[v] = jaw(m0.positions[v]);
      m.normals[v] = jaw.rotation * m0.normals[v];
    }
  }
  {
    const auto& m0 = neutral_.part(Part::MouthCavity).mesh;
    auto& m = posed_.part(Part::MouthCavity).mesh;
    for (size_t v = 0; v < m0.positions.size(); ++v) {
      m.positions[v] = glm::mix(m0.positions[v], jaw(m0.positions[v]), cavity_floor(m0.positions[v]));
    }
    cavity_normals_.compute(m);
  }
  // 5. Eyeballs turn about their centres (yaw about +y, then pitch about +x).
  for (int eye = 0; eye < 2; ++eye) {
    const glm::vec2 angles = eye == 0 ? pose.left_eye_rad : pose.right_eye_rad;
    const glm::mat3 turn = eye_turn(angles);
    const Part part = eye == 0 ? Part::LeftEye : Part::RightEye;
    const auto& m0 = neutral_.part(part).mesh;
    auto& m = posed_.part(part).mesh;
    for (size_t v = 0; v < m0.positions.size(); ++v) {
      m.positions[v] = eye_centre_[eye] + turn * (m0.positions[v] - eye_centre_[eye]);
      m.normals[v] = turn * m0.normals[v];
    }
  }
  // The upper teeth and the eye sockets stay with the skull: start from the neutral.
  for (size_t k = 0; k < posed_.parts.size(); ++k) {
    if (!follows_skull_only(posed_.parts[k].part)) continue;
    posed_.parts[k].mesh.positions = neutral_.parts[k].mesh.positions;
    posed_.parts[k].mesh.normals = neutral_.parts[k].mesh.normals;
  }
  // 6. The head turns about the top of the spine, the neck blending it out.
  const glm::quat head = head_rotation(pose);
  const bool turned = glm::angle(head) > 1e-7f;
  if (turned) {
    const glm::mat3 full = glm::mat3_cast(head);
    cv::parallel_for_(cv::Range(0, static_cast<int>(skin.positions.size())), [&](const cv::Range& range) {
      for (int v = range.start; v < range.end; ++v) {
        const float f = head_follow_[v];
        if (f <= 0.0f) continue;
        const glm::mat3 r = f >= 1.0f ? full : glm::mat3_cast(glm::slerp(glm::quat(1, 0, 0, 0), head, f));
        skin.positions[v] = spine_pivot_ + r * (skin.positions[v] - spine_pivot_);
      }
    });
    for (auto& hp : posed_.parts) {
      if (hp.part == Part::Skin) continue;
      for (size_t v = 0; v < hp.mesh.positions.size(); ++v) {
        hp.mesh.positions[v] = spine_pivot_ + full * (hp.mesh.positions[v] - spine_pivot_);
        hp.mesh.normals[v] = full * hp.mesh.normals[v];
      }
    }
  }
  // 7. Skin normals; FDP positions follow their vertices.
  skin_normals_.compute(skin);
  posed_.refresh_fdp_positions();
  if (auto it = posed_.fdps.find("11.5"); it != posed_.fdps.end())
    it->second.position = spine_pivot_ + glm::mat3_cast(head) * (neutral_.fdps.at("11.5").position - spine_pivot_);
  return posed_;
}

}  // namespace faceover::puppet
