#include "faceover/tracker/pose.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

namespace faceover::tracker {

double eye_separation_px(const PoseFeatures& f) { return cv::norm(f.left_eye_px - f.right_eye_px); }

NeutralHead make_neutral(const PoseFeatures& f) {
  NeutralHead n;
  n.eye_separation_px = eye_separation_px(f);
  n.head_width_px = f.right_head_side_x_px - f.left_head_side_x_px;
  n.head_depth_px = kHeadDepthPerEyeSeparation * n.eye_separation_px;
  n.bridge_of_nose_px = f.bridge_of_nose_px;
  n.delta = yaw_delta(f);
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

CylinderSides cylinder_sides(const NeutralHead& n) {
  CylinderSides c;
  if (!(n.head_width_px > 0) || !(n.head_depth_px > 0)) return c;
  // The neutral sides' offsets from the bridge: δ₀ = (NBN − NLH)/NHW − 1/2.
  const double left = n.head_width_px * (0.5 + n.delta), right = n.head_width_px * (0.5 - n.delta);
  if (!(left > 0) || !(right > 0)) return c;
  c.left_rad = std::asin(std::min(1.0, left / n.head_depth_px));
  c.right_rad = std::asin(std::min(1.0, right / n.head_depth_px));
  return c;
}

double cylinder_delta(double yaw_rad, const CylinderSides& c) {
  const double t = std::clamp(yaw_rad, -M_PI / 2, M_PI / 2);
  // In units of R: the bridge at sin θ; each side at sin(θ ± φ) until that passes the
  // silhouette (±90°), where the side's skin has gone behind the head and the scan ends on
  // the silhouette itself.
  const double bridge = std::sin(t);
  const double right = std::sin(std::min(t + c.right_rad, M_PI / 2));
  const double left = std::sin(std::max(t - c.left_rad, -M_PI / 2));
  return (bridge - 0.5 * (left + right)) / (right - left);
}

double cylinder_yaw_rad(double delta, const NeutralHead& n) {
  const CylinderSides c = cylinder_sides(n);
  if (!c.valid()) return 0.0;
  // δ(θ) increases from −1/2 at −90° to +1/2 at +90° (PoseCylinder.DeltaRisesFromMinusAHalfToAHalfAndIsTheNeutralsAtZero):
  // bisection; 32 halvings of π leave < 1e-9 rad.
  double lo = -M_PI / 2, hi = M_PI / 2;
  while (hi - lo > 1e-9) {
    const double mid = 0.5 * (lo + hi);
    (cylinder_delta(mid, c) < delta ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

HeadPose angles_of_rotation(const cv::Matx33d& r) {
  const cv::Vec3d n = r * cv::Vec3d(0, 0, -1), e = r * cv::Vec3d(1, 0, 0);
  HeadPose p;
  p.yaw_rad = std::atan2(n[0], -n[2]);
  p.pitch_rad = std::atan2(n[1], std::hypot(n[0], n[2]));
  p.roll_rad = std::atan2(-e[1], e[0]);
  return p;
}

namespace {
cv::Matx33d camera_of(cv::Size s) {
  const double f = s.width;
  return {f, 0, (s.width - 1) / 2.0, 0, f, (s.height - 1) / 2.0, 0, 0, 1};
}
}  // namespace

bool PointPose::set_neutral(const PointPoseNeutral& n) {
  model_ok_ = false;
  have_guess_ = false;
  neutral_ = n;
  if (!n.valid()) return false;
  const cv::Matx33d k = camera_of(n.frame_size);
  const double f = k(0, 0), cx = k(0, 2), cy = k(1, 2);
  // Depth at which the neutral eye separation is one model unit.
  const double z0 = f / cv::norm(n.left_eye_px - n.right_eye_px);
  auto back = [&](cv::Point2d p, double z) { return cv::Point3d((p.x - cx) / f * z, (p.y - cy) / f * z, z); };
  const cv::Point3d re = back(n.right_eye_px, z0), le = back(n.left_eye_px, z0);
  const cv::Point3d origin = 0.5 * (re + le);
  const cv::Point3d nose = back(n.nose_px, z0 - nose_depth_per_es_);
  model_ = {re - origin, le - origin, nose - origin};
  neutral_t_ = cv::Vec3d(origin.x, origin.y, origin.z);
  model_ok_ = true;
  return true;
}

std::optional<HeadPose> PointPose::estimate(cv::Point2d re, cv::Point2d le, cv::Point2d nose) {
  if (!valid()) return std::nullopt;
  // Three points have up to four exact solutions (P3P). Iterating from the last pose let one
  // bad frame lock the pose into a mirrored head for good (cap12 with sub-pixel eyes: pitch
  // +60° from frame ~600 to the end). Every frame starts from the neutral rotation instead,
  // so the solution nearest to frontal is found; only the translation is carried over.
  rvec_ = cv::Vec3d(0, 0, 0);
  if (!have_guess_) tvec_ = neutral_t_;
  const std::vector<cv::Point2d> img{re, le, nose};
  cv::Vec3d r = rvec_, t = tvec_;
  bool ok = false;
  try {
    ok = cv::solvePnP(model_, img, camera_of(neutral_.frame_size), cv::noArray(), r, t, true, cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || !(t[2] > 0) || !std::isfinite(r[0] + r[1] + r[2])) {
    have_guess_ = false;
    return std::nullopt;
  }
  rvec_ = r;
  tvec_ = t;
  have_guess_ = true;
  cv::Matx33d rot;
  cv::Rodrigues(r, rot);
  return angles_of_rotation(rot);
}

int32_t angle_to_fap_units(double angle_rad) { return static_cast<int32_t>(std::lround(angle_rad * 1e5)); }

HeadRotationFaps to_faps(const HeadPose& pose) {
  return {angle_to_fap_units(pose.pitch_rad), angle_to_fap_units(pose.yaw_rad), angle_to_fap_units(pose.roll_rad)};
}

}  // namespace faceover::tracker
