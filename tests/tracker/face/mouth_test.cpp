#include "faceover/tracker/mouth.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "synthetic_face.h"

namespace faceover::tracker {
namespace {

TEST(Lyons, ClassifierEquation) {
  EXPECT_TRUE(lyons_inside_mouth(60, 50, 60));    // m = 56.7 < 70, g = 50 < m
  EXPECT_FALSE(lyons_inside_mouth(60, 70, 50));   // m = 60, g = 70 > m
  EXPECT_FALSE(lyons_inside_mouth(80, 60, 73));   // m = 71 ≥ 70
  EXPECT_FALSE(lyons_inside_mouth(80, 60, 70));   // m = 70 exactly: not < 70
  EXPECT_TRUE(lyons_inside_mouth(80, 60, 69));    // m = 69.67
  EXPECT_FALSE(lyons_inside_mouth(30, 30, 30));   // g = m
  EXPECT_TRUE(lyons_inside_mouth(20, 5, 10));
}

TEST(Lyons, ScaledClassifierScalesOnlyTheBrightnessTest) {
  EXPECT_TRUE(lyons_inside_mouth_scaled(60, 50, 60, 1.0));
  EXPECT_FALSE(lyons_inside_mouth_scaled(60, 50, 60, 1.3));  // m·gain = 73.7
  EXPECT_TRUE(lyons_inside_mouth_scaled(100, 80, 100, 0.5));  // m·gain = 46.7
  EXPECT_FALSE(lyons_inside_mouth_scaled(40, 50, 40, 0.5));  // g > m whatever the gain
}

TEST(PeakBounds, RunOfBinsContainingTheMean) {
  const std::vector<int> d{0, 1, 3, 0, 2, 5, 2, 0};
  EXPECT_EQ(peak_bounds_containing(d, 5.2), cv::Vec2i(4, 6));
  EXPECT_EQ(peak_bounds_containing(d, 1.6), cv::Vec2i(1, 2));
  EXPECT_EQ(peak_bounds_containing(d, 3.0), cv::Vec2i(1, 2));  // mean on an empty bin: nearest non-empty
  EXPECT_EQ(peak_bounds_containing(d, 5.0, 2), cv::Vec2i(5, 5));  // floor: only bins > 2
  EXPECT_EQ(peak_bounds_containing({0, 0, 0}, 1.0), cv::Vec2i(-1, -1));
  EXPECT_EQ(peak_bounds_containing({}, 0.0), cv::Vec2i(-1, -1));
}

// Skin with a dark open mouth of known size: a filled rectangle 30 × 12 px.
cv::Mat mouth_image(double brightness) {
  cv::Mat img(60, 100, CV_8UC3, cv::Scalar(120, 150, 205) * brightness);
  img(cv::Rect(35, 24, 30, 12)).setTo(cv::Scalar(25, 20, 40) * brightness);
  return img;
}

TEST(Mouth, WidthAndHeightRelativeToEyeSeparation) {
  MouthThresholds t;
  t.normalise_to_m = 0;  // the paper's classifier as printed
  const MouthMeasurement m = measure_mouth(mouth_image(1.0), {0, 0, 100, 60}, 60.0, t);
  ASSERT_TRUE(m.found);
  EXPECT_EQ(m.bounds_px, cv::Rect(35, 24, 30, 12));
  EXPECT_NEAR(m.width, 30.0 / 60.0, 1e-12);
  EXPECT_NEAR(m.height, 12.0 / 60.0, 1e-12);
  EXPECT_NEAR(m.mean_px.x, 49.5, 1e-9);
  EXPECT_TRUE(m.open);
  EXPECT_EQ(m.au26, 1.f);  // 0.2 ≥ 0.16
  EXPECT_EQ(m.au20, 0.f);
  // Outline: top and bottom row of each column, dilated once.
  EXPECT_EQ(m.outline_mask.at<uchar>(24, 50), 255);
  EXPECT_EQ(m.outline_mask.at<uchar>(35, 50), 255);
  EXPECT_EQ(m.outline_mask.at<uchar>(30, 50), 0);
}

TEST(Mouth, NoiseOutsideThePeakDoesNotWidenTheMouth) {
  cv::Mat img = mouth_image(1.0);
  img(cv::Rect(5, 50, 4, 4)).setTo(cv::Scalar(10, 5, 20));  // a dark speck far from the mouth
  MouthThresholds t;
  t.normalise_to_m = 0;
  const MouthMeasurement m = measure_mouth(img, {0, 0, 100, 60}, 60.0, t);
  EXPECT_EQ(m.bounds_px, cv::Rect(35, 24, 30, 12));
}

TEST(Mouth, SingleDilateErodeClosesOnePixelHoles) {
  cv::Mat img = mouth_image(1.0);
  img(cv::Rect(50, 24, 1, 12)).setTo(cv::Scalar(120, 150, 205));  // a 1-px bright column (a tooth gap)
  MouthThresholds t;
  t.normalise_to_m = 0;
  const MouthMeasurement m = measure_mouth(img, {0, 0, 100, 60}, 60.0, t);
  EXPECT_EQ(m.bounds_px.width, 30);
  EXPECT_EQ(m.inside_mask.at<uchar>(30, 50), 255);
}

TEST(Mouth, ClosedMouthAndPucker) {
  cv::Mat closed(60, 100, CV_8UC3, cv::Scalar(120, 150, 205));
  const MouthMeasurement c = measure_mouth(closed, {0, 0, 100, 60}, 60.0);
  EXPECT_FALSE(c.found);
  EXPECT_FALSE(c.open);
  EXPECT_EQ(c.au16 + c.au20 + c.au26, 0.f);
  cv::Mat pucker(60, 100, CV_8UC3, cv::Scalar(120, 150, 205));
  cv::ellipse(pucker, cv::Point(50, 30), cv::Size(8, 7), 0, 0, 360, cv::Scalar(25, 20, 40), cv::FILLED);
  const MouthMeasurement p = measure_mouth(pucker, {0, 0, 100, 60}, 60.0);  // 17 × 15 px: round, narrow
  EXPECT_EQ(p.au16, 1.f);
  EXPECT_EQ(p.au20, 0.f);
}

TEST(Mouth, NormalisationMakesTheResultIndependentOfExposure) {
  MouthThresholds t;  // default: normalised to m = 200
  const MouthMeasurement bright = measure_mouth(mouth_image(1.0), {0, 0, 100, 60}, 60.0, t);
  const MouthMeasurement dim = measure_mouth(mouth_image(0.4), {0, 0, 100, 60}, 60.0, t);
  EXPECT_EQ(bright.bounds_px, dim.bounds_px);
  // The paper's fixed m < 70 classifies the dim skin as mouth too.
  t.normalise_to_m = 0;
  const MouthMeasurement dim_paper = measure_mouth(mouth_image(0.4), {0, 0, 100, 60}, 60.0, t);
  EXPECT_GT(dim_paper.bounds_px.area(), bright.bounds_px.area());
}

TEST(Mouth, BadInputIsNotFound) {
  EXPECT_FALSE(measure_mouth(cv::Mat(), {0, 0, 10, 10}, 60).found);
  EXPECT_FALSE(measure_mouth(cv::Mat(10, 10, CV_8UC1), {0, 0, 10, 10}, 60).found);
  EXPECT_FALSE(measure_mouth(mouth_image(1), {200, 200, 10, 10}, 60).found);
  EXPECT_FALSE(measure_mouth(mouth_image(1), {0, 0, 100, 60}, 0).found);
}


TEST(MouthCalibration, ThresholdsFollowTheNeutralMouthByHand) {
  // A closed mouth that shows a 0.04 ES lip line: open at 0.04 + 0.05, closed below 0.06.
  const auto t = calibrate_mouth(0.04, {0.07, 0.05, 0.03});
  EXPECT_NEAR(t.open_height, 0.09, 1e-12);
  EXPECT_NEAR(t.close_height, 0.06, 1e-12);
  // No lip line at all: the floor 0.07 holds.
  const auto z = calibrate_mouth(0.0, {0.07, 0.05, 0.03});
  EXPECT_NEAR(z.open_height, 0.07, 1e-12);
  EXPECT_NEAR(z.close_height, 0.04, 1e-12);
}

TEST(MouthCalibration, HysteresisDoesNotFlickerAtOneThreshold) {
  Hysteresis h(0.09, 0.06);
  const double levels[] = {0.05, 0.085, 0.09, 0.07, 0.061, 0.089, 0.059, 0.08, 0.095};
  const bool expect[] = {false, false, true, true, true, true, false, false, true};
  for (std::size_t i = 0; i < std::size(levels); ++i) EXPECT_EQ(h.push(levels[i]), expect[i]) << i;
}

TEST(MouthCalibration, NewThresholdsKeepTheHysteresisState) {
  Hysteresis h(0.25, 0.22);
  EXPECT_FALSE(h.push(0.12));
  h.set_thresholds(0.07, 0.04);
  EXPECT_TRUE(h.push(0.12));
  h.set_thresholds(0.10, 0.05);
  EXPECT_TRUE(h.on());           // on stays on until the level falls below the new off
  EXPECT_TRUE(h.push(0.06));
  EXPECT_FALSE(h.push(0.049));
  EXPECT_FALSE(h.push(0.09));
}

// The drawn lips (synthetic_face.h) are darker than the skin; their corners are known.
LipCorners corners_of(const testing::DrawnFace& f) { return find_lip_corners(f.draw(), f.right_eye(), f.left_eye()); }

TEST(LipCorners, TheDrawnLipsAreReadCornerToCornerLevelAndRolled) {
  for (const double roll : {0.0, 10.0, -12.0}) {
    testing::DrawnFace f;
    f.roll_deg = roll;
    const LipCorners c = corners_of(f);
    ASSERT_TRUE(c.found) << roll;
    const double es = f.eye_separation;
    // The ellipse's tips are a pixel or two thin, so the line's depth falls through 40 %
    // of the middle's just inside them: within 0.03 ES of the drawn corners.
    EXPECT_NEAR(c.width, 2 * f.mouth_half_width_px() / es, 0.03) << roll;
    EXPECT_LT(cv::norm(c.right_px - f.right_lip_corner()), 0.03 * es) << roll;
    EXPECT_LT(cv::norm(c.left_px - f.left_lip_corner()), 0.03 * es) << roll;
  }
}

TEST(LipCorners, AWiderMouthReadsWiderAndMovingTheFaceDoesNot) {
  testing::DrawnFace f;
  const LipCorners n = corners_of(f);
  testing::DrawnFace smile = f;
  smile.mouth_half_width_per_es = 0.48;  // each corner 0.1 ES further out
  const LipCorners s = corners_of(smile);
  ASSERT_TRUE(n.found && s.found);
  EXPECT_NEAR(s.width - n.width, 2 * (smile.mouth_half_width_px() - f.mouth_half_width_px()) / f.eye_separation, 0.02);
  testing::DrawnFace moved = f;
  moved.head_centre += cv::Point2d(37, 21);  // the whole face, 37 px right and 21 px down
  const LipCorners m = corners_of(moved);
  ASSERT_TRUE(m.found);
  EXPECT_NEAR(m.width, n.width, 0.01);
  EXPECT_NEAR(m.right_px.x - n.right_px.x, 37, 0.5);
  EXPECT_NEAR(m.right_px.y - n.right_px.y, 21, 1.0);
}

TEST(LipCorners, AnOpenMouthIsReadCornerToCorner) {
  // Open, the lips part right to their corners, as a real mouth's do: the drawn opening
  // (0.3 ES half width) is made as wide as the lips.
  testing::DrawnFace f;
  f.mouth_open_height = 18;
  f.mouth_half_width_per_es = 0.31;
  const LipCorners c = corners_of(f);
  ASSERT_TRUE(c.found);
  // The opening is far darker than the lips; its blurred end reaches past the corner by
  // about 1 px a side here (0.02 ES): within 0.045 ES, under 3 px.
  EXPECT_NEAR(c.width, 2 * f.mouth_half_width_px() / f.eye_separation, 0.045);
}

TEST(LipCorners, NoLineOrADarkBandAcrossTheWholeMouthGivesNoReading) {
  testing::DrawnFace f;
  cv::Mat flat(f.size, CV_8UC3, f.skin);
  EXPECT_FALSE(find_lip_corners(flat, f.right_eye(), f.left_eye()).found);
  // A moustache wider than the search band: the line runs to the band's end, no corner.
  cv::Mat band = f.draw();
  const cv::Point2d lip = f.bridge() + cv::Point2d(0, f.eye_separation);
  cv::rectangle(band, cv::Point(int(lip.x - 60), int(lip.y - 4)), cv::Point(int(lip.x + 60), int(lip.y + 4)), {40, 45, 60},
                cv::FILLED);
  EXPECT_FALSE(find_lip_corners(band, f.right_eye(), f.left_eye()).found);
  EXPECT_FALSE(find_lip_corners(cv::Mat(), f.right_eye(), f.left_eye()).found);
  EXPECT_FALSE(find_lip_corners(f.draw(), f.right_eye(), f.right_eye() + cv::Point2d(1, 0)).found);  // eyes 1 px apart
  EXPECT_FALSE(find_lip_corners(cv::Mat(f.size, CV_8UC1, cv::Scalar(100)), f.right_eye(), f.left_eye()).found);
}

}  // namespace
}  // namespace faceover::tracker
