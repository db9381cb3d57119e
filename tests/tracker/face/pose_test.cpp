// The paper's pose formulas against hand-computed values, and their MPEG-4 signs
// against synthetic geometry (standards.md §1.5).
#include "faceover/tracker/pose.h"

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>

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


// A rendered head for the point pose: eyes and the nose point of a rigid head, placed in
// the camera frame at known rotations and translations and projected by cv::projectPoints
// through the camera the tracker assumes (focal length = frame width).
struct RenderedHead {
  cv::Size frame{640, 480};
  double es_mm = 63, nose_below_mm = 35, nose_front_mm = 0.3 * 63;  // the model's proportions
  struct Points {
    cv::Point2d right_eye, left_eye, nose;
  };
  // yaw + = turn to the subject's left, pitch + = head down (MPEG-4), about the eyes' midpoint.
  Points project(double yaw_deg, double pitch_deg, cv::Vec3d t_mm) const {
    const double y = -yaw_deg * M_PI / 180, p = pitch_deg * M_PI / 180;
    const cv::Matx33d ry(std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y));
    const cv::Matx33d rx(1, 0, 0, 0, std::cos(p), -std::sin(p), 0, std::sin(p), std::cos(p));
    cv::Vec3d rvec;
    cv::Rodrigues(cv::Mat(ry * rx), rvec);
    const std::vector<cv::Point3d> head{{-es_mm / 2, 0, 0}, {es_mm / 2, 0, 0}, {0, nose_below_mm, -nose_front_mm}};
    const double f = frame.width;
    const cv::Matx33d k(f, 0, (frame.width - 1) / 2.0, 0, f, (frame.height - 1) / 2.0, 0, 0, 1);
    std::vector<cv::Point2d> img;
    cv::projectPoints(head, rvec, t_mm, k, cv::noArray(), img);
    return {img[0], img[1], img[2]};
  }
};

PointPose neutral_pose(const RenderedHead& h, const RenderedHead::Points& n) {
  PointPose pose(h.nose_front_mm / h.es_mm);
  EXPECT_TRUE(pose.set_neutral({n.right_eye, n.left_eye, n.nose, h.frame}));
  return pose;
}

TEST(PointPose, RecoversKnownRotationsWithTheNeutralFrameAsZero) {
  const RenderedHead h;
  const cv::Vec3d at(0, 0, 600);
  const auto n = h.project(0, 0, at);
  for (const auto& [yaw, pitch] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {-15.0, 0.0}, {0.0, 10.0}, {0.0, -8.0}, {8.0, 6.0}}) {
    PointPose pose = neutral_pose(h, n);
    const auto q = h.project(yaw, pitch, at);
    const auto r = pose.estimate(q.right_eye, q.left_eye, q.nose);
    ASSERT_TRUE(r) << yaw << "," << pitch;
    EXPECT_NEAR(r->yaw_rad * 180 / M_PI, yaw, 0.3) << yaw << "," << pitch;
    EXPECT_NEAR(r->pitch_rad * 180 / M_PI, pitch, 0.3) << yaw << "," << pitch;
  }
}

TEST(PointPose, TranslationWithoutRotationKeepsPitchAndYawZero) {
  // The webcam case of issue 12: the actor leans towards the camera and sinks in the
  // frame. The paper's pitch reads the bridge moving down as rotation; the point pose does not.
  const RenderedHead h;
  const auto n = h.project(0, 0, {0, 0, 600});
  for (const cv::Vec3d& t : {cv::Vec3d(0, 60, 600), cv::Vec3d(0, 40, 450), cv::Vec3d(-70, -30, 700), cv::Vec3d(50, 0, 600)}) {
    PointPose pose = neutral_pose(h, n);
    const auto q = h.project(0, 0, t);
    const auto r = pose.estimate(q.right_eye, q.left_eye, q.nose);
    ASSERT_TRUE(r) << t;
    EXPECT_NEAR(r->pitch_rad * 180 / M_PI, 0, 0.2) << t;
    EXPECT_NEAR(r->yaw_rad * 180 / M_PI, 0, 0.2) << t;
  }
  // The paper's formula on the same frames: the bridge 60 mm lower reads as pitch.
  const auto q = h.project(0, 0, {0, 60, 600});
  PoseFeatures f0{n.left_eye, n.right_eye, n.right_eye.x - 40, n.left_eye.x + 40, 0.5 * (n.left_eye + n.right_eye)};
  PoseFeatures f1{q.left_eye, q.right_eye, q.right_eye.x - 40, q.left_eye.x + 40, 0.5 * (q.left_eye + q.right_eye)};
  EXPECT_GT(pitch_rad(f1, make_neutral(f0)) * 180 / M_PI, 20.0);
}

TEST(PointPose, RotationAndTranslationTogetherAndInvalidInput) {
  const RenderedHead h;
  const auto n = h.project(0, 0, {0, 0, 600});
  PointPose pose = neutral_pose(h, n);
  const auto q = h.project(-6, 9, {30, 50, 520});
  const auto r = pose.estimate(q.right_eye, q.left_eye, q.nose);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->yaw_rad * 180 / M_PI, -6, 0.3);
  EXPECT_NEAR(r->pitch_rad * 180 / M_PI, 9, 0.3);
  PointPose none;
  EXPECT_FALSE(none.estimate(q.right_eye, q.left_eye, q.nose));
  EXPECT_FALSE(none.set_neutral({{10, 10}, {10, 10}, {10, 30}, {640, 480}}));  // coincident eyes
}

TEST(PointPose, OneWildFrameDoesNotLockTheFollowingFramesIntoAMirroredHead) {
  // Three points have up to four exact poses. A frame whose nose point was matched far off
  // (here: above the eye line) must not carry its rotation into the next frames' solve:
  // each later frame gives the pose a fresh solve gives.
  const RenderedHead h;
  const cv::Vec3d at(0, 0, 600);
  const auto n = h.project(0, 0, at);
  for (const double wild_dy : {-60.0, -120.0, 80.0}) {
    SCOPED_TRACE(wild_dy);
    PointPose pose = neutral_pose(h, n);
    const auto w = h.project(5, 5, at);
    pose.estimate(w.right_eye, w.left_eye, w.nose + cv::Point2d(0, wild_dy));
    for (const auto& [yaw, pitch] : {std::pair{4.0, 6.0}, {-3.0, -5.0}, {0.0, 12.0}}) {
      const auto q = h.project(yaw, pitch, at);
      const auto r = pose.estimate(q.right_eye, q.left_eye, q.nose);
      ASSERT_TRUE(r);
      EXPECT_NEAR(r->yaw_rad * 180 / M_PI, yaw, 0.3);
      EXPECT_NEAR(r->pitch_rad * 180 / M_PI, pitch, 0.3);
    }
  }
}

TEST(PointPose, AnglesOfRotationHaveTheMpeg4Signs) {
  const double t = 0.2, c = std::cos(t), s = std::sin(t);
  EXPECT_NEAR(angles_of_rotation(cv::Matx33d(1, 0, 0, 0, c, -s, 0, s, c)).pitch_rad, t, 1e-12);  // nose down
  EXPECT_NEAR(angles_of_rotation(cv::Matx33d(c, 0, s, 0, 1, 0, -s, 0, c)).yaw_rad, -t, 1e-12);   // nose to image left
  EXPECT_NEAR(angles_of_rotation(cv::Matx33d(c, -s, 0, s, c, 0, 0, 0, 1)).roll_rad, -t, 1e-12);  // left eye drops
}

// The cylinder yaw (pose.h cylinder_yaw_rad) against a head built and turned here in 3-D,
// seen from above: the section at the scan row is a circle of radius r about the yaw axis,
// the bridge on it straight ahead, the eyes ±ES/2 beside the bridge, and the forehead's skin
// the arc from `left_rad` (towards the image's left) to `right_rad` (towards its right) of
// the bridge. Every point is turned by a rotation matrix about the vertical axis and
// projected orthographically (x = x_axis + scale·X); the head sides are the extremes of
// the arc's points that face the camera, as the skin scan finds them. Nothing here uses the
// model's closed form.
struct TopViewHead {
  double es_px = 60, r_px = 111;  // r = NHD = 1.85 × ES, the paper's head depth
  double left_rad = 0.47, right_rad = 0.47;
  PoseFeatures seen(double yaw_rad, double x_axis_px = 320, double scale = 1) const {
    // yaw > 0 (MPEG-4: turn to the subject's left) takes the bridge to the image right.
    const cv::Matx22d turn(std::cos(yaw_rad), std::sin(yaw_rad), -std::sin(yaw_rad), std::cos(yaw_rad));
    auto view = [&](double x, double z) { return turn * cv::Vec2d(x, z); };  // (X right, Z towards the camera)
    auto image_x = [&](double x_rotated) { return x_axis_px + scale * x_rotated; };
    double lo = 1e9, hi = -1e9;
    const int n = 200000;
    for (int i = 0; i <= n; ++i) {
      const double a = -left_rad + (left_rad + right_rad) * i / n;  // angle from the bridge
      const cv::Vec2d p = view(r_px * std::sin(a), r_px * std::cos(a));
      const cv::Vec2d normal = p * (1.0 / r_px);
      if (normal[1] <= 0) continue;  // facing away: behind the head
      lo = std::min(lo, image_x(p[0]));
      hi = std::max(hi, image_x(p[0]));
    }
    PoseFeatures f;
    f.left_eye_px = {image_x(view(es_px / 2, r_px)[0]), 150};
    f.right_eye_px = {image_x(view(-es_px / 2, r_px)[0]), 150};
    f.bridge_of_nose_px = {image_x(view(0, r_px)[0]), 150};
    f.left_head_side_x_px = lo;
    f.right_head_side_x_px = hi;
    return f;
  }
};

constexpr double kDeg = M_PI / 180;

TEST(PoseCylinder, ATurnedHeadGivesBackItsYawFromTheNeutralFrame) {
  // Tolerance 0.001 rad (0.06°): the arc is sampled in 200 000 steps.
  for (const auto& [l, r] : {std::pair{27.0, 27.0}, {32.0, 22.0}, {45.0, 15.0}, {12.0, 40.0}}) {
    TopViewHead h;
    h.left_rad = l * kDeg;
    h.right_rad = r * kDeg;
    const NeutralHead n = make_neutral(h.seen(0));
    ASSERT_NEAR(n.head_depth_px, h.r_px, 1e-9);
    for (const double deg : {-80.0, -60.0, -45.0, -30.0, -12.0, -3.0, 0.0, 2.0, 8.0, 20.0, 40.0, 65.0, 80.0}) {
      const double yaw = cylinder_yaw_rad(yaw_delta(h.seen(deg * kDeg)), n);
      EXPECT_NEAR(yaw, deg * kDeg, 1e-3) << l << "/" << r << " at " << deg << "°";
    }
  }
}

TEST(PoseCylinder, TranslationAndDistanceWithoutRotationGiveZeroYaw) {
  TopViewHead h;
  h.left_rad = 30 * kDeg;
  h.right_rad = 24 * kDeg;
  const NeutralHead n = make_neutral(h.seen(0));
  // Moved 73 px sideways and 35 % nearer the camera, not turned: still the neutral δ.
  EXPECT_NEAR(cylinder_yaw_rad(yaw_delta(h.seen(0, 393, 1.35)), n), 0.0, 1e-9);
  EXPECT_NEAR(cylinder_yaw_rad(yaw_delta(h.seen(0, 250, 0.7)), n), 0.0, 1e-9);
  // The same turn anywhere and at any distance reads the same.
  EXPECT_NEAR(cylinder_yaw_rad(yaw_delta(h.seen(0.35, 250, 0.7)), n), 0.35, 1e-3);
  EXPECT_NEAR(cylinder_yaw_rad(yaw_delta(h.seen(-0.35, 393, 1.35)), n), -0.35, 1e-3);
}

TEST(PoseCylinder, ThePapersFormulaReadsATenthOfTheTurnOfSkinEdgesThatTurnWithTheHead) {
  // Cap12's neutral head width, 1.69 NES (docs/tracker.md), centred: φ = asin(1.69 / 3.7).
  TopViewHead h;
  h.left_rad = h.right_rad = std::asin(1.69 / (2 * 1.85));
  const NeutralHead n = make_neutral(h.seen(0));
  for (const double deg : {-20.0, -5.0, 10.0, 25.0}) {
    const PoseFeatures f = h.seen(deg * kDeg);
    const double phi = h.left_rad;
    // The paper's atan(δ·NHW/NHD) with δ = tan θ·tan(φ/2)/2 and NHW/NHD = 2 sin φ.
    EXPECT_NEAR(estimate_pose(f, n).yaw_rad, std::atan(std::tan(deg * kDeg) * std::tan(phi / 2) * std::sin(phi)), 1e-4)
        << deg;
    EXPECT_NEAR(estimate_pose(f, n).yaw_rad / (deg * kDeg), 0.11, 0.01) << deg;  // measured on cap12: 0.12
    EXPECT_NEAR(cylinder_yaw_rad(yaw_delta(f), n), deg * kDeg, 1e-3) << deg;
  }
}

TEST(PoseCylinder, DeltaRisesFromMinusAHalfToAHalfAndIsTheNeutralsAtZero) {
  for (const auto& [l, r] : {std::pair{27.0, 27.0}, {50.0, 10.0}, {5.0, 80.0}}) {
    TopViewHead h;
    h.left_rad = l * kDeg;
    h.right_rad = r * kDeg;
    const NeutralHead n = make_neutral(h.seen(0));
    const CylinderSides c = cylinder_sides(n);
    ASSERT_TRUE(c.valid());
    EXPECT_NEAR(c.left_rad, l * kDeg, 1e-4);
    EXPECT_NEAR(c.right_rad, r * kDeg, 1e-4);
    EXPECT_NEAR(cylinder_delta(0, c), n.delta, 1e-12);
    EXPECT_NEAR(cylinder_delta(M_PI / 2, c), 0.5, 1e-12);
    EXPECT_NEAR(cylinder_delta(-M_PI / 2, c), -0.5, 1e-12);
    double last = -1;
    for (int i = -900; i <= 900; ++i) {
      const double d = cylinder_delta(i * 0.1 * kDeg, c);
      EXPECT_GT(d, last) << l << "/" << r << " at " << i * 0.1 << "°";
      last = d;
    }
    // δ beyond the model's range: a full quarter turn, never more.
    EXPECT_NEAR(cylinder_yaw_rad(0.7, n), M_PI / 2, 1e-9);
    EXPECT_NEAR(cylinder_yaw_rad(-0.7, n), -M_PI / 2, 1e-9);
  }
}

TEST(PoseCylinder, AHeadWithoutTwoSidesOrDepthGivesZero) {
  NeutralHead n = make_neutral(neutral_features());
  EXPECT_NE(cylinder_yaw_rad(0.1, n), 0.0);
  NeutralHead no_width = n;
  no_width.head_width_px = 0;
  EXPECT_EQ(cylinder_yaw_rad(0.1, no_width), 0.0);
  NeutralHead no_depth = n;
  no_depth.head_depth_px = 0;
  EXPECT_EQ(cylinder_yaw_rad(0.1, no_depth), 0.0);
  NeutralHead outside = n;  // the neutral bridge beyond the image-left side
  outside.delta = -0.6;
  EXPECT_FALSE(cylinder_sides(outside).valid());
  EXPECT_EQ(cylinder_yaw_rad(0.1, outside), 0.0);
}

}  // namespace
}  // namespace faceover::tracker
