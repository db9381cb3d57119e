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
#include <optional>
#include <vector>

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
  /// δ₀, the neutral frame's δ (yaw_delta): where the sides sit on the cylinder of
  /// cylinder_yaw_rad. The paper's yaw does not use it.
  double delta = 0;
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

// ---------------------------------------------------------------------------------------
// Beyond the paper (issue 12, session 9): what δ means when the head sides turn with the
// head. The paper's yaw = atan(δ·NHW/NHD) reads δ as if the sides stayed on the rotation
// axis (the head's silhouette) while the bridge, NHD in front of it, swings by NHD·sin(yaw):
// 1.85·π/180 = 0.032 ES per degree. The sides the tracker finds are the edges of the
// forehead's skin (find_head_sides), points on the head's surface that turn with it:
// against the reference on the tune clip cap12 the bridge moves only 0.0044 ES per degree
// relative to them (docs/tracker.md), so δ, and the paper's yaw, is about a tenth of the turn.
//
// The cylinder model: the head's horizontal section at the scan row is a circle of radius
// R = NHD (the paper's head depth, bridge to axis) about the yaw axis; the bridge lies on
// it straight ahead and the sides on it at angles φ_L, φ_R from the bridge, sin φ = (the
// neutral frame's distance from the bridge to that side) / NHD. Seen orthographically
// after a turn θ the bridge is at R·sin θ and the sides at R·sin(θ − φ_L), R·sin(θ + φ_R);
// a side whose angle passes ±90° has gone behind the head and the scan ends on the
// silhouette, ±R. δ(θ) rises from −1/2 at −90° to +1/2 at +90° and equals δ₀ at θ = 0. For
// a centred head (φ_L = φ_R = φ, both in view) δ = tan θ·tan(φ/2)/2, so the paper's
// formula, atan(2δ·sin φ), has the small-angle gain sin φ·tan(φ/2): 0.11 for cap12's
// NHW ≈ 1.7 NES (φ ≈ 27°); 0.12 was measured there. It is exact only for φ = 90°, sides on
// the silhouette with NHW = 2·NHD.

/// The sides' angles on the cylinder, seen from the yaw axis: φ = asin(min(1, s / NHD))
/// with s = the neutral frame's distance from the bridge to that side (from NHW and δ₀).
struct CylinderSides {
  double left_rad = 0, right_rad = 0;  ///< the side at the image's left (LH) and right
  bool valid() const { return left_rad > 0 && right_rad > 0; }
};
/// Invalid (zero) when NHW, NHD or either side's distance is not > 0.
CylinderSides cylinder_sides(const NeutralHead& n);
/// The model's δ after a turn of `yaw_rad` (clamped to ±π/2; MPEG-4 sign).
double cylinder_delta(double yaw_rad, const CylinderSides& sides);
/// The yaw whose model δ is `delta` (bisection to 1e-9 rad over ±π/2; δ beyond the model's
/// ±1/2 gives ±π/2). The neutral frame is zero yaw by construction (δ = δ₀ there), so an
/// actor whose forehead skin is not centred on the bridge is not read as turned. 0 when
/// cylinder_sides(n) is invalid.
double cylinder_yaw_rad(double delta, const NeutralHead& n);

// ---------------------------------------------------------------------------------------
// Beyond the paper: a pose from tracked points that separates rotation from translation
// (issue 12). The paper's pitch reads any vertical movement of the bridge as rotation;
// here three tracked points (both eyes and a point on the nose) are fitted by
// cv::solvePnP to a rigid model built from the neutral frame, so moving the whole head
// leaves the angles at 0 and only a change of the points' relative layout rotates it.
//
// The camera is assumed (no calibration is known): focal length = frame width in pixels,
// principal point at the frame centre. The model: the neutral frame's three image points
// back-projected at the depth where the neutral eye separation is one unit, the nose
// `nose_depth_per_es` nearer the camera than the eyes (a generic face: the tip and
// nostrils stand ~0.3 ES in front of the eyes). The neutral frame is zero rotation by
// construction. With three points solvePnP (SOLVEPNP_ITERATIVE) needs an initial guess:
// the neutral rotation every frame (the solution nearest to frontal; three points have up
// to four) and the last frame's translation.

/// The neutral frame's three points (source pixels) and the assumed camera.
struct PointPoseNeutral {
  cv::Point2d right_eye_px, left_eye_px, nose_px;
  cv::Size frame_size;
  bool valid() const { return frame_size.width > 0 && cv::norm(left_eye_px - right_eye_px) > 1; }
};

/// MPEG-4 yaw, pitch, roll of a rotation of the model frame (x image right, y down, z
/// away from the camera; the face looks along −z): yaw = atan2(n.x, −n.z), pitch =
/// atan2(n.y, √(n.x²+n.z²)) with n = R·(0,0,−1), roll = atan2(−e.y, e.x), e = R·(1,0,0).
HeadPose angles_of_rotation(const cv::Matx33d& r);

class PointPose {
 public:
  explicit PointPose(double nose_depth_per_es = 0.3) : nose_depth_per_es_(nose_depth_per_es) {}
  /// Builds the model. Returns false (and stays invalid) for degenerate points.
  bool set_neutral(const PointPoseNeutral& neutral);
  const PointPoseNeutral& neutral() const { return neutral_; }
  bool valid() const { return neutral_.valid() && model_ok_; }
  /// The rotation of this frame's points against the neutral model; nullopt when
  /// solvePnP fails or the model is not set. Keeps the translation as the next guess.
  std::optional<HeadPose> estimate(cv::Point2d right_eye_px, cv::Point2d left_eye_px, cv::Point2d nose_px);
  /// Forgets the last pose (the next guess is the neutral one), e.g. after a loss.
  void reset_guess() { have_guess_ = false; }

 private:
  double nose_depth_per_es_;
  PointPoseNeutral neutral_;
  bool model_ok_ = false;
  std::vector<cv::Point3d> model_;
  cv::Vec3d neutral_t_, rvec_, tvec_;
  bool have_guess_ = false;
};

/// MPEG-4 FAP values 48 (head_pitch), 49 (head_yaw), 50 (head_roll) in the angle unit
/// AU = 1e-5 rad, rounded to the nearest integer.
struct HeadRotationFaps {
  int32_t fap48_pitch = 0, fap49_yaw = 0, fap50_roll = 0;
};
HeadRotationFaps to_faps(const HeadPose& pose);
int32_t angle_to_fap_units(double angle_rad);

}  // namespace faceover::tracker
