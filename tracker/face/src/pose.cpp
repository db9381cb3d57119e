#include "faceover/tracker/pose.h"

#include <algorithm>
#include <cmath>

namespace faceover::tracker {

double eye_separation_px(const PoseFeatures& f) { return cv::norm(f.left_eye_px - f.right_eye_px); }

NeutralHead make_neutral(const PoseFeatures& f) {
  NeutralHead n;
  n.eye_separation_px = eye_separation_px(f);
  n.head_width_px = f.right_head_side_x_px - f.left_head_side_x_px;
  n.head_depth_px = kHeadDepthPerEyeSeparation * n.eye_separation_px;
  n.bridge_of_nose_px = f.bridge_of_nose_px;
  return n;
}

double yaw_delta(const PoseFeatures& f) {
  const double hw = f.right_head_side_x_px - f.left_head_side_x_px;
  if (!(hw > 0)) return 0.0;
  return (f.bridge_of_nose_px.x - (0.5 * hw + f.left_head_side_x_px)) / hw;
}

double yaw_rad(double delta, const NeutralHead& n) {
  if (!(n.head_depth_px > 0)) return 0.0;
  return std::atan(delta * n.head_width_px / n.head_depth_px);
}

double pitch_rad(const PoseFeatures& f, const NeutralHead& n) {
  const double es = eye_separation_px(f);
  if (!(es > 0) || !(n.eye_separation_px > 0)) return 0.0;
  const double hd = kHeadDepthPerEyeSeparation * es;
  const double epsilon = es / n.eye_separation_px;
  const double arg = (f.bridge_of_nose_px.y - n.bridge_of_nose_px.y) / hd * epsilon;
  return std::asin(std::clamp(arg, -1.0, 1.0));
}

double roll_rad(const PoseFeatures& f) {
  const double dx = f.left_eye_px.x - f.right_eye_px.x;
  if (dx == 0.0) return 0.0;
  return std::atan((f.right_eye_px.y - f.left_eye_px.y) / dx);
}

HeadPose estimate_pose(const PoseFeatures& f, const NeutralHead& n) {
  HeadPose p;
  p.delta = yaw_delta(f);
  p.yaw_rad = yaw_rad(p.delta, n);
  p.pitch_rad = pitch_rad(f, n);
  p.roll_rad = roll_rad(f);
  p.epsilon = n.eye_separation_px > 0 ? eye_separation_px(f) / n.eye_separation_px : 1.0;
  return p;
}

int32_t angle_to_fap_units(double angle_rad) { return static_cast<int32_t>(std::lround(angle_rad * 1e5)); }

HeadRotationFaps to_faps(const HeadPose& pose) {
  return {angle_to_fap_units(pose.pitch_rad), angle_to_fap_units(pose.yaw_rad), angle_to_fap_units(pose.roll_rad)};
}

}  // namespace faceover::tracker
