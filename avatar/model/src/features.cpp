// 3-D feature points from the two photos (paper §2.2).
#include "faceover/model/features.h"

#include <algorithm>

#include "faceover/mpeg4/fdp.h"
#include "faceover/support/error.h"

namespace faceover::model {

glm::vec2 PhotoProjection::front_px(glm::vec3 head) const {
  const glm::vec3 p = head_to_photo(head);
  return {p.x, -p.y};
}

glm::vec2 PhotoProjection::side_px(glm::vec3 head) const {
  const glm::vec3 p = head_to_photo(head);
  return {p.z / k_side_to_front, -(p.y - offset_y) / k_side_to_front};
}

FeaturePoints feature_points(const Markup& markup, const Head& generic, const std::string& source) {
  validate_markup(markup, source);
  const auto& F = markup.front.points_px;
  const auto& S = markup.side.points_px;
  FeaturePoints out;
  PhotoProjection& pr = out.projection;
  // One scale for both photos from the forehead-to-chin distance (11.1 -> 2.1).
  const float front_len = F.at("2.1").y - F.at("11.1").y;
  const float side_len = S.at("2.1").y - S.at("11.1").y;
  pr.k_side_to_front = front_len / side_len;
  const float k = pr.k_side_to_front;
  pr.offset_y = 0.5f * ((-F.at("2.1").y - k * -S.at("2.1").y) + (-F.at("11.1").y - k * -S.at("11.1").y));
  auto side_yz = [&](const std::string& id) {
    const glm::vec2 s = S.at(id);
    return glm::vec2(k * -s.y + pr.offset_y, k * s.x);
  };
  const auto& ears = ear_fdps();
  const auto& side_only = side_only_fdps();
  auto in = [](const std::vector<std::string>& v, const std::string& id) { return std::find(v.begin(), v.end(), id) != v.end(); };
  // The midline from the front photo's midline points.
  float x0 = 0;
  int n0 = 0;
  for (const auto& id : midline_fdps())
    if (F.count(id)) {
      x0 += F.at(id).x;
      ++n0;
    }
  x0 /= static_cast<float>(n0);
  for (const auto& id : side_marked_fdps()) {
    const glm::vec2 yz = side_yz(id);
    if (in(side_only, id)) {
      out.photo_space[id] = glm::vec3(x0, yz.x, yz.y);
      continue;
    }
    const glm::vec2 f = F.at(id);
    out.photo_space[id] = in(ears, id) ? glm::vec3(f.x, yz.x, yz.y) : glm::vec3(f.x, -f.y, yz.y);
  }
  // The left side mirrors the right about the midline, which is a plane.
  for (const auto& id : midline_fdps()) out.photo_space[id].x = x0;
  for (const auto& id : side_marked_fdps()) {
    const auto fid = mpeg4::FdpId::parse(id);
    const std::string partner = mpeg4::mirror(fid).to_string();
    if (partner == id) continue;
    glm::vec3 p = out.photo_space[id];
    p.x = 2 * x0 - p.x;
    out.photo_space[partner] = p;
  }
  // Global scale (+ translation) onto the generic head, least squares. The photo
  // space has y up and z towards the viewer like the head, so no rotation is needed.
  glm::dvec3 pm(0), gm(0);
  const auto& ids = conformance_fdps();
  for (const auto& id : ids) {
    if (!generic.fdps.count(id)) throw Error("generic head has no FDP " + id);
    pm += glm::dvec3(out.photo_space.at(id));
    gm += glm::dvec3(generic.fdps.at(id).position);
  }
  pm /= static_cast<double>(ids.size());
  gm /= static_cast<double>(ids.size());
  double num = 0, den = 0;
  for (const auto& id : ids) {
    const glm::dvec3 a = glm::dvec3(out.photo_space.at(id)) - pm, b = glm::dvec3(generic.fdps.at(id).position) - gm;
    num += glm::dot(a, b);
    den += glm::dot(a, a);
  }
  if (den <= 0 || num <= 0) throw Error(source + ": the marked points are degenerate (all at one place?)");
  pr.scale = static_cast<float>(num / den);
  pr.translation = glm::vec3(gm - (num / den) * pm);
  for (const auto& id : ids) out.head_space[id] = pr.photo_to_head(out.photo_space.at(id));
  return out;
}

}  // namespace faceover::model
