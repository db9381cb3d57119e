// faceover/tracker/pose.h — head pose by the paper's formulas (Prometheus §3.1, Fig. 5).
//
// Inputs are image pixel coordinates (x right, y down). "Left" for an eye is the
// subject's own left eye, which a camera facing the actor sees on the image's right
// (larger x). For the head sides the paper's LH is read as the side at the image's
// left (smaller x): with that reading the paper's δ is the offset of the bridge of the
// nose from the midpoint of the head sides, in head widths, and a centred head gives
// δ = 0. The formula as printed, BNx − 0.5·HW + LHx, cannot be 0 for a centred head in
// any frame where LHx ≥ 0; we read it as BNx − (0.5·HW + LHx) (docs/tracker.md).
//
// Output angles are in radians with the MPEG-4 signs (standards.md §1.5):
//   pitch > 0: head pitches down  (bridge of the nose moves down the image),
//   yaw   > 0: head turns to the subject's left (the bridge moves to the image right),
//   roll  > 0: head rolls to the subject's right (top of the head moves to the image
//              left, the subject's left eye rises in the image).
// The paper's roll formula assumes y up; in image coordinates (y down) it is
// atan((REy − LEy)/(LEx − REx)).
#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace faceover::tracker {

/// The paper's head-depth constant: HD = ES × 1.85.
inline constexpr double kHeadDepthPerEyeSeparation = 1.85;

/// Measurements of the neutral (unrotated, expressionless) head, in source pixels.
struct NeutralHead {
  double head_width_px = 0;         ///< NHW
  double head_depth_px = 0;         ///< NHD = 1.85 × NES
  cv::Point2d bridge_of_nose_px;    ///< NBN
  double eye_separation_px = 0;     ///< NES
  bool valid() const { return head_width_px > 0 && eye_separation_px > 0; }
};

/// One frame's features the pose is computed from (source pixels).
struct PoseFeatures {
  cv::Point2d left_eye_px;          ///< LE, subject's left (image right)
  cv::Point2d right_eye_px;         ///< RE, subject's right (image left)
  double left_head_side_x_px = 0;   ///< LH: head side at the image's left (smaller x)
  double right_head_side_x_px = 0;  ///< the other side (larger x)
  cv::Point2d bridge_of_nose_px;    ///< BN
};

struct HeadPose {
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;
  double delta = 0;  ///< the paper's δ (dimensionless)
  double epsilon = 1;  ///< the paper's ε = ES/NES
};

/// Eye separation |LE − RE| in pixels.
double eye_separation_px(const PoseFeatures& f);
/// NeutralHead from the features of a frame taken as neutral.
NeutralHead make_neutral(const PoseFeatures& f);
/// δ = (BNx − (0.5·HW + LHx)) / HW, HW = right side − left side. 0 when HW <= 0.
double yaw_delta(const PoseFeatures& f);
/// yaw = atan(δ · NHW / NHD).
double yaw_rad(double delta, const NeutralHead& n);
/// pitch = asin((BNy − NBNy)/HD · ε), HD = 1.85·ES, ε = ES/NES; the argument is
/// clamped to [−1, 1].
double pitch_rad(const PoseFeatures& f, const NeutralHead& n);
/// roll = atan((REy − LEy)/(LEx − REx)) in image coordinates (the paper's formula in y-up).
double roll_rad(const PoseFeatures& f);
/// All three, with δ and ε.
HeadPose estimate_pose(const PoseFeatures& f, const NeutralHead& n);

/// MPEG-4 FAP values 48 (head_pitch), 49 (head_yaw), 50 (head_roll) in the angle unit
/// AU = 1e-5 rad, rounded to the nearest integer.
struct HeadRotationFaps {
  int32_t fap48_pitch = 0, fap49_yaw = 0, fap50_roll = 0;
};
HeadRotationFaps to_faps(const HeadPose& pose);
int32_t angle_to_fap_units(double angle_rad);

}  // namespace faceover::tracker
