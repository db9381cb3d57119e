#include "faceover/tracker/head.h"

#include <gtest/gtest.h>

#include "faceover/tracker/pose.h"
#include "synthetic_face.h"

namespace faceover::tracker {
namespace {

using testing::DrawnFace;

SkinModel skin_of(const DrawnFace& f, const cv::Mat& img) {
  return SkinModel::sample(img, cv::Rect(int(f.head_centre.x) - 20, int(f.head_centre.y) + 20, 40, 10));
}

TEST(HeadSides, ScanFindsTheEdgesOfASkinBand) {
  cv::Mat img(100, 200, CV_8UC3, cv::Scalar(150, 160, 150));
  img(cv::Rect(50, 0, 101, 100)).setTo(cv::Scalar(120, 150, 205));  // skin from x = 50 to 150
  const SkinModel skin = SkinModel::sample(img, {90, 60, 20, 20});
  const HeadSides s = find_head_sides(img, skin, {100, 70}, 40);
  EXPECT_EQ(s.scan_y_px, 42);  // 70 − 0.7 × 40
  EXPECT_EQ(s.left_x_px, 50);
  EXPECT_EQ(s.right_x_px, 150);
  EXPECT_EQ(s.width_px(), 100);
}

TEST(HeadSides, SmallGapsAreCrossedLargeOnesStopTheScan) {
  cv::Mat img(100, 200, CV_8UC3, cv::Scalar(150, 160, 150));
  img(cv::Rect(50, 0, 101, 100)).setTo(cv::Scalar(120, 150, 205));
  img(cv::Rect(130, 0, 2, 100)).setTo(cv::Scalar(30, 30, 30));  // a 2-px strand of hair
  img(cv::Rect(65, 0, 6, 100)).setTo(cv::Scalar(30, 30, 30));   // a 6-px gap
  const SkinModel skin = SkinModel::sample(img, {90, 60, 20, 20});
  const HeadSides s = find_head_sides(img, skin, {100, 70}, 40);
  EXPECT_EQ(s.right_x_px, 150);
  EXPECT_EQ(s.left_x_px, 71);
}

TEST(HeadSides, DrawnHeadSidesAndYawSign) {
  DrawnFace face;
  cv::Mat img = face.draw();
  const SkinModel skin = skin_of(face, img);
  const HeadSides s = find_head_sides(img, skin, face.bridge(), face.eye_separation);
  // The ellipse's half-width at the scan row, by geometry.
  const double dy = s.scan_y_px - face.head_centre.y;
  const double half = face.head_axes.width * std::sqrt(1 - dy * dy / double(face.head_axes.height * face.head_axes.height));
  EXPECT_NEAR(s.left_x_px, face.head_centre.x - half, 1.5);
  EXPECT_NEAR(s.right_x_px, face.head_centre.x + half, 1.5);
  PoseFeatures neutral{face.left_eye(), face.right_eye(), s.left_x_px, s.right_x_px, face.bridge()};
  const NeutralHead n = make_neutral(neutral);
  EXPECT_NEAR(yaw_delta(neutral), 0.0, 0.01);

  // Features shifted 12 px to the image right inside the same head: the subject turned
  // to their left, positive MPEG-4 yaw, δ = 12 / HW.
  face.feature_dx = 12;
  img = face.draw();
  const HeadSides s2 = find_head_sides(img, skin, face.bridge(), face.eye_separation);
  PoseFeatures turned{face.left_eye(), face.right_eye(), s2.left_x_px, s2.right_x_px, face.bridge()};
  EXPECT_NEAR(yaw_delta(turned), 12.0 / s2.width_px(), 0.012);
  EXPECT_NEAR(estimate_pose(turned, n).yaw_rad, std::atan(12.0 / s2.width_px() * n.head_width_px / n.head_depth_px), 0.012);
  EXPECT_GT(estimate_pose(turned, n).yaw_rad, 0.05);
  face.feature_dx = -12;
  img = face.draw();
  const HeadSides s3 = find_head_sides(img, skin, face.bridge(), face.eye_separation);
  PoseFeatures other{face.left_eye(), face.right_eye(), s3.left_x_px, s3.right_x_px, face.bridge()};
  EXPECT_LT(estimate_pose(other, n).yaw_rad, -0.05);
}

TEST(HeadSides, BadInputLeavesZeroWidth) {
  const SkinModel skin;
  EXPECT_EQ(find_head_sides(cv::Mat(), skin, {10, 10}, 20).width_px(), 0);
  EXPECT_EQ(find_head_sides(cv::Mat(50, 50, CV_8UC3), skin, {10, 2}, 20).width_px(), 0);  // scan row above the frame
}

TEST(Regions, SixRegionsLieWhereFigure6PutsThem) {
  const cv::Point2d le(260, 150), re(200, 150);
  HeadSides sides;
  sides.left_x_px = 150;
  sides.right_x_px = 310;
  const FaceRegions r = make_regions(le, re, sides, {400, 300});
  EXPECT_LT(r.forehead.br().y, r.brow.br().y);
  EXPECT_LE(r.brow.br().y, 150);
  EXPECT_GT(r.nose.y, 150);
  EXPECT_GT(r.mouth.y, r.nose.br().y);
  EXPECT_EQ(r.mouth, cv::Rect(185, 195, 90, 51));  // BN ± 0.75 ES, BN.y + 0.75..1.6 ES
  EXPECT_LT(r.right_crows_feet.br().x, 200);
  EXPECT_GT(r.left_crows_feet.x, 260);
  EXPECT_GE(r.right_crows_feet.x, 150);  // inside the head side
  EXPECT_LE(r.left_crows_feet.br().x, 310);
  const FaceRegions edge = make_regions({30, 10}, {5, 10}, sides, {40, 40});
  EXPECT_TRUE((edge.forehead & cv::Rect(0, 0, 40, 40)) == edge.forehead);  // clipped to the frame
}

}  // namespace
}  // namespace faceover::tracker
