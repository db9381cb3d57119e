#include "placement.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "faceover/support/error.h"

namespace faceover::plugin {
namespace {

// The camera stands this many sphere radii from the pivot: a long lens, as a studio
// camera framing a head, so perspective is mild and the sphere's box stays tight.
constexpr float kDistanceRadii = 6.0f;

glm::vec3 fdp(const model::Head& head, const char* id) {
  const auto it = head.fdps.find(id);
  if (it == head.fdps.end()) throw Error(std::string("avatar: FDP ") + id + " is missing");
  return it->second.position;
}

}  // namespace

HeadGeometry measure_head(const model::Head& head) {
  HeadGeometry g;
  g.pivot = fdp(head, "7.1");
  const glm::vec3 chin = fdp(head, "2.1"), crown = fdp(head, "11.4");
  g.height_m = crown.y - chin.y;
  g.centre = glm::vec3(0.5f * (chin.x + crown.x), 0.5f * (chin.y + crown.y), g.pivot.z);
  g.eye_separation_m = glm::length(fdp(head, "3.5") - fdp(head, "3.6"));
  float r2 = 0;
  for (const auto& part : head.parts)
    for (const glm::vec3& p : part.mesh.positions) r2 = std::max(r2, glm::dot(p - g.pivot, p - g.pivot));
  g.radius_m = std::sqrt(r2);
  if (!(g.height_m > 0) || !(g.radius_m > 0) || !(g.eye_separation_m > 0))
    throw Error("avatar: degenerate head (chin above crown, or no vertices)");
  return g;
}

Framing frame_head(const HeadGeometry& g, const Placement& pl, const FrameFormat& frame) {
  const double par = frame.pixel_aspect > 0 ? frame.pixel_aspect : 1.0;
  const double H = frame.height_px, W = frame.width_px;
  const double px_per_m = pl.head_height * H / g.height_m;  // vertical pixels per metre at the head
  const double d = kDistanceRadii * g.radius_m;
  const double focal_px = px_per_m * d;
  const double half_h_px = focal_px * std::tan(std::asin(g.radius_m / d));
  Framing f;
  // One pixel of margin each side for the antialiased edge.
  const int box_h = static_cast<int>(std::ceil(2 * half_h_px)) + 2;
  const int box_w = static_cast<int>(std::ceil(2 * half_h_px / par)) + 2;
  // The pivot's place in the frame: the head's centre at (x, y), plus the follow offset.
  const glm::dvec3 centre_to_pivot = glm::dvec3(g.pivot - g.centre);
  const double cx = pl.x * W + (centre_to_pivot.x + pl.offset_es.x * g.eye_separation_m) * px_per_m / par;
  const double cy = pl.y * H + (-centre_to_pivot.y + pl.offset_es.y * g.eye_separation_m) * px_per_m;
  const int x0 = static_cast<int>(std::floor(cx - 0.5 * box_w));
  const int y0 = static_cast<int>(std::floor(cy - 0.5 * box_h));
  f.box = cv::Rect(x0, y0, box_w, box_h);
  const double shift_x_px = cx - (x0 + 0.5 * box_w), shift_y_px = cy - (y0 + 0.5 * box_h);

  const float near_m = static_cast<float>(std::max(0.01 * d, d - 1.5 * g.radius_m));
  const float far_m = static_cast<float>(d + 1.5 * g.radius_m);
  const float top = static_cast<float>(near_m * 0.5 * box_h / focal_px);
  const float right = static_cast<float>(near_m * 0.5 * box_w * par / focal_px);
  glm::mat4 projection = glm::frustum(-right, right, -top, top, near_m, far_m);
  // Clip-space translation = a shift in normalised device coordinates after the divide.
  const glm::mat4 shift = glm::translate(glm::mat4(1.0f), glm::vec3(static_cast<float>(2 * shift_x_px / box_w),
                                                                    static_cast<float>(-2 * shift_y_px / box_h), 0.0f));
  f.camera.projection = shift * projection;
  f.camera.view = glm::lookAt(g.pivot + glm::vec3(0, 0, static_cast<float>(d)), g.pivot, glm::vec3(0, 1, 0));
  return f;
}

cv::Rect covered_rect(const std::vector<const render::Mesh*>& meshes, const Framing& f, const glm::mat4& model,
                      const FrameFormat& frame, int margin_px) {
  const glm::mat4 mvp = f.camera.projection * f.camera.view * model;
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  for (const render::Mesh* mesh : meshes)
    for (const glm::vec3& p : mesh->positions) {
      const glm::vec4 c = mvp * glm::vec4(p, 1.0f);
      if (c.w <= 0) continue;
      const float nx = c.x / c.w, ny = c.y / c.w;
      x0 = std::min(x0, nx);
      x1 = std::max(x1, nx);
      y0 = std::min(y0, ny);
      y1 = std::max(y1, ny);
    }
  if (x1 < x0) return {};
  // NDC -> frame pixels (y down).
  const auto px = [&](float nx) { return f.box.x + (nx + 1.0f) * 0.5f * static_cast<float>(f.box.width); };
  const auto py = [&](float ny) { return f.box.y + (1.0f - ny) * 0.5f * static_cast<float>(f.box.height); };
  const int left = static_cast<int>(std::floor(px(x0))) - margin_px, right = static_cast<int>(std::ceil(px(x1))) + margin_px;
  const int top = static_cast<int>(std::floor(py(y1))) - margin_px, bottom = static_cast<int>(std::ceil(py(y0))) + margin_px;
  const cv::Rect frame_rect(0, 0, static_cast<int>(frame.width_px), static_cast<int>(frame.height_px));
  return cv::Rect(cv::Point(left, top), cv::Point(right, bottom)) & f.box & frame_rect;
}

Framing crop(const Framing& f, const cv::Rect& sub) {
  Framing out = f;
  out.box = sub;
  // Clip-space affine map taking the sub-rectangle's NDC range onto [-1, 1].
  const float ax = static_cast<float>(f.box.width) / static_cast<float>(sub.width);
  const float ay = static_cast<float>(f.box.height) / static_cast<float>(sub.height);
  const float bx = ax - 1.0f - 2.0f * static_cast<float>(sub.x - f.box.x) / static_cast<float>(sub.width);
  const float by = 1.0f + 2.0f * static_cast<float>(sub.y - f.box.y) / static_cast<float>(sub.height) - ay;
  glm::mat4 m(1.0f);
  m[0][0] = ax;
  m[1][1] = ay;
  m[3][0] = bx;
  m[3][1] = by;
  out.camera.projection = m * f.camera.projection;
  return out;
}

glm::mat4 head_rotation(const HeadGeometry& g, float fap48_au, float fap49_au, float fap50_au, double extra_pitch_rad,
                        double extra_yaw_rad, double extra_roll_rad) {
  const float pitch = static_cast<float>(fap48_au * 1e-5 + extra_pitch_rad);
  const float yaw = static_cast<float>(fap49_au * 1e-5 + extra_yaw_rad);
  const float roll = static_cast<float>(fap50_au * 1e-5 + extra_roll_rad);
  glm::mat4 m = glm::translate(glm::mat4(1.0f), g.pivot);
  m = glm::rotate(m, yaw, glm::vec3(0, 1, 0));
  m = glm::rotate(m, pitch, glm::vec3(1, 0, 0));
  m = glm::rotate(m, roll, glm::vec3(0, 0, 1));
  return glm::translate(m, -g.pivot);
}

StudioLight studio_light(double key_intensity, double key_azimuth_deg, double key_elevation_deg,
                         double fill_intensity, double ambient) {
  auto direction = [](double azimuth_deg, double elevation_deg) {
    const double az = glm::radians(azimuth_deg), el = glm::radians(elevation_deg);
    // Positive azimuth: towards the frame's left (-x in view space).
    return glm::normalize(glm::vec3(static_cast<float>(-std::sin(az) * std::cos(el)), static_cast<float>(std::sin(el)),
                                    static_cast<float>(std::cos(az) * std::cos(el))));
  };
  StudioLight l;
  l.key_direction = direction(key_azimuth_deg, key_elevation_deg);
  l.key_intensity = static_cast<float>(key_intensity);
  l.fill_direction = direction(-key_azimuth_deg, 0.5 * key_elevation_deg);
  l.fill_intensity = static_cast<float>(fill_intensity);
  l.ambient = static_cast<float>(ambient);
  return l;
}

}  // namespace faceover::plugin
