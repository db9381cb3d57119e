// The paper's pose formulas against hand-computed values, and their MPEG-4 signs
// against synthetic geometry (standards.md §1.5).
#include "faceover/tracker/pose.h"

#include <cmath>

#include <gtest/gtest.h>

namespace faceover::tracker {
namespace {

// Eyes 60 px apart, head sides at 160 and 300 (HW = 140, midpoint 230 = the bridge).
PoseFeatures neutral_features() {
  PoseFeatures f;
  f.left_eye_px = {260, 150};
  f.right_eye_px = {200, 150};
  f.left_head_side_x_px = 160;
  f.right_head_side_x_px = 300;
  f.bridge_of_nose_px = {230, 150};
  return f;
}

TEST(Pose, NeutralMeasurements) {
  const NeutralHead n = make_neutral(neutral_features());
  EXPECT_DOUBLE_EQ(n.eye_separation_px, 60.0);
  EXPECT_DOUBLE_EQ(n.head_width_px, 140.0);
  EXPECT_DOUBLE_EQ(n.head_depth_px, 111.0);  // 1.85 × 60
  EXPECT_DOUBLE_EQ(n.bridge_of_nose_px.x, 230.0);
}

TEST(Pose, CentredHeadHasZeroDeltaAndZeroAngles) {
  const auto f = neutral_features();
  const HeadPose p = estimate_pose(f, make_neutral(f));
  EXPECT_DOUBLE_EQ(p.delta, 0.0);
  EXPECT_DOUBLE_EQ(p.yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(p.pitch_rad, 0.0);
  EXPECT_DOUBLE_EQ(p.roll_rad, 0.0);
  EXPECT_DOUBLE_EQ(p.epsilon, 1.0);
}

TEST(Pose, YawMatchesHandComputedValue) {
  const NeutralHead n = make_neutral(neutral_features());
  auto f = neutral_features();
  f.bridge_of_nose_px.x = 244;  // δ = (244 − (70 + 160)) / 140 = 0.1
  EXPECT_NEAR(yaw_delta(f), 0.1, 1e-12);
  // atan(0.1 × 140 / 111), computed by hand: 0.1254636415
  EXPECT_NEAR(estimate_pose(f, n).yaw_rad, 0.1254636415, 1e-9);
  // Bridge to the image right = the subject turned to their left = positive MPEG-4 yaw.
  EXPECT_GT(estimate_pose(f, n).yaw_rad, 0.0);
  f.bridge_of_nose_px.x = 216;
  EXPECT_LT(estimate_pose(f, n).yaw_rad, 0.0);
}

TEST(Pose, PitchMatchesHandComputedValueAndPositiveIsDown) {
  const NeutralHead n = make_neutral(neutral_features());
  auto f = neutral_features();
  f.bridge_of_nose_px.y += 10;
  f.left_eye_px.y += 10;
  f.right_eye_px.y += 10;
  // asin(10 / 111 × 1), by hand: 0.0902124026
  EXPECT_NEAR(pitch_rad(f, n), 0.0902124026, 1e-9);
  f.bridge_of_nose_px.y -= 20;
  EXPECT_NEAR(pitch_rad(f, n), -0.0902124026, 1e-9);
}

TEST(Pose, PitchUsesEpsilonAndCurrentHeadDepth) {
  const NeutralHead n = make_neutral(neutral_features());
  PoseFeatures f;
  f.left_eye_px = {275, 170};  // ES = 90, ε = 1.5, HD = 166.5
  f.right_eye_px = {185, 170};
  f.bridge_of_nose_px = {230, 170};  // 20 px below NBN
  f.left_head_side_x_px = 125;
  f.right_head_side_x_px = 335;
  EXPECT_NEAR(pitch_rad(f, n), std::asin(20.0 / 166.5 * 1.5), 1e-12);
  EXPECT_NEAR(estimate_pose(f, n).epsilon, 1.5, 1e-12);
}

TEST(Pose, PitchArgumentIsClamped) {
  const NeutralHead n = make_neutral(neutral_features());
  auto f = neutral_features();
  f.bridge_of_nose_px.y += 1000;
  EXPECT_NEAR(pitch_rad(f, n), M_PI / 2, 1e-12);
}

TEST(Pose, RollMatchesHandComputedValueWithMpegSign) {
  auto f = neutral_features();
  f.left_eye_px.y = 140;  // the subject's left eye (image right) rises: rolled to their right
  // atan(10 / 60), by hand: 0.1651486774
  EXPECT_NEAR(roll_rad(f), 0.1651486774, 1e-9);
  f.left_eye_px.y = 160;
  EXPECT_NEAR(roll_rad(f), -0.1651486774, 1e-9);
}

TEST(Pose, RollOfARotatedEyePairEqualsTheRotation) {
  // Rotating the image counter-clockwise on screen by θ (top of the head to the image
  // left, i.e. to the subject's right) must give roll = +θ.
  for (double deg : {-20.0, -5.0, 3.0, 12.0}) {
    const double th = deg * M_PI / 180.0;
    const cv::Point2d c(230, 150);
    auto rot = [&](cv::Point2d p) {  // counter-clockwise on screen with y down
      const cv::Point2d d = p - c;
      return c + cv::Point2d(d.x * std::cos(th) + d.y * std::sin(th), -d.x * std::sin(th) + d.y * std::cos(th));
    };
    auto f = neutral_features();
    f.left_eye_px = rot(f.left_eye_px);
    f.right_eye_px = rot(f.right_eye_px);
    EXPECT_NEAR(roll_rad(f), th, 1e-12) << deg;
  }
}

TEST(Pose, FapCodingIsInAngleUnits) {
  HeadPose p;
  p.pitch_rad = 0.0902124026;
  p.yaw_rad = -0.1254636415;
  p.roll_rad = 0.1651486774;
  const HeadRotationFaps faps = to_faps(p);
  EXPECT_EQ(faps.fap48_pitch, 9021);
  EXPECT_EQ(faps.fap49_yaw, -12546);
  EXPECT_EQ(faps.fap50_roll, 16515);
  EXPECT_EQ(angle_to_fap_units(10.0 * M_PI / 180.0), 17453);  // standards.md §1.5
}

TEST(Pose, DegenerateInputGivesZeroNotNaN) {
  PoseFeatures f;  // everything zero
  NeutralHead n;
  const HeadPose p = estimate_pose(f, n);
  EXPECT_EQ(p.yaw_rad, 0.0);
  EXPECT_EQ(p.pitch_rad, 0.0);
  EXPECT_EQ(p.roll_rad, 0.0);
}

}  // namespace
}  // namespace faceover::tracker
