#include "faceover/tracker/brows.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "synthetic_face.h"

namespace faceover::tracker {
namespace {

using testing::DrawnFace;

// Skin (grey 190) with a dark bar (grey 60), 0.15 ES thick and 0.8 ES wide, whose last dark
// row is the one nearest `edge_es` above `iris`, rotated by `roll_deg` about the iris
// (counter-clockwise on screen, as DrawnFace::roll_deg). `*drawn_es` = the edge as drawn:
// between that row and the next, half a pixel below the row's centre.
cv::Mat bar_above(cv::Point2d iris, double es, double edge_es, double roll_deg = 0, double* drawn_es = nullptr) {
  cv::Mat img(300, 400, CV_8UC3, cv::Scalar(190, 190, 190));
  const int bottom = int(std::lround(iris.y - edge_es * es));
  const int top = int(std::lround(iris.y - (edge_es + 0.15) * es));
  const int x0 = int(std::lround(iris.x - 0.4 * es)), x1 = int(std::lround(iris.x + 0.4 * es));
  img(cv::Range(top, bottom + 1), cv::Range(x0, x1 + 1)).setTo(cv::Scalar(60, 60, 60));
  if (drawn_es) *drawn_es = (iris.y - (bottom + 0.5)) / es;
  if (roll_deg != 0) cv::warpAffine(img, img, cv::getRotationMatrix2D(iris, roll_deg, 1.0), img.size(), cv::INTER_LINEAR,
                                    cv::BORDER_REPLICATE);
  return img;
}

cv::Point2d along_of(double roll_deg) {
  const double th = roll_deg * M_PI / 180.0;
  return {std::cos(th), -std::sin(th)};  // counter-clockwise on screen: the image right end goes up
}

// A rectangle's lower edge drawn at a known height is read there, at any eye separation,
// level and rolled: the band is resampled along the eye line.
TEST(BrowHeight, ADrawnEdgesHeightIsReadInEyeSeparations) {
  const cv::Point2d iris(200, 200);
  for (double es : {40.0, 60.0, 90.0})
    for (double edge : {0.25, 0.33, 0.45})
      for (double roll : {0.0, 12.0}) {
        SCOPED_TRACE(::testing::Message() << "es " << es << " edge " << edge << " roll " << roll);
        double drawn = 0;
        const cv::Mat img = bar_above(iris, es, edge, roll, &drawn);
        const auto h = brow_height_per_es(img, iris, along_of(roll), es);
        ASSERT_TRUE(h.has_value());
        // Within a fifth of a pixel of the drawn edge (the rolled bar's edge is resampled twice).
        EXPECT_NEAR(*h, drawn, 0.2 / es);
      }
}

TEST(BrowHeight, NoReadingWithoutAnEdgeOffTheFrameOrForOddInput) {
  const cv::Point2d iris(200, 200);
  const cv::Mat flat(300, 400, CV_8UC3, cv::Scalar(190, 190, 190));
  EXPECT_FALSE(brow_height_per_es(flat, iris, {1, 0}, 60));
  // Light above, dark below (an upper lid's shadow, a brow's upper edge): the wrong way
  // round for a brow's lower edge.
  cv::Mat inverted = flat.clone();
  inverted.rowRange(int(iris.y - 0.3 * 60), 300).setTo(cv::Scalar(60, 60, 60));
  EXPECT_FALSE(brow_height_per_es(inverted, iris, {1, 0}, 60));
  // Too near the frame's top for the band (0.65 ES + padding above the iris).
  EXPECT_FALSE(brow_height_per_es(bar_above({200, 40}, 60, 0.3), {200, 40}, {1, 0}, 60));
  EXPECT_FALSE(brow_height_per_es(cv::Mat(), iris, {1, 0}, 60));
  EXPECT_FALSE(brow_height_per_es(cv::Mat(300, 400, CV_32FC1, cv::Scalar(0)), iris, {1, 0}, 60));
  EXPECT_FALSE(brow_height_per_es(flat, iris, {0, 0}, 60));
  EXPECT_FALSE(brow_height_per_es(flat, iris, {1, 0}, 0));
  // An 8-bit grey frame is read as well as a BGR one.
  cv::Mat grey;
  cv::cvtColor(bar_above(iris, 60, 0.3), grey, cv::COLOR_BGR2GRAY);
  ASSERT_TRUE(brow_height_per_es(grey, iris, {1, 0}, 60));
  EXPECT_NEAR(*brow_height_per_es(grey, iris, {1, 0}, 60), 0.3, 0.01);
}

// The drawn face's brows (arcs over each eye) raised by a known number of pixels: the
// height rises by that many ES on both eyes, level and rolled 10°; the whole face moved
// and scaled (nearer the camera) without raising the brows keeps the height.
TEST(BrowHeight, ADrawnFacesBrowRaiseIsReadAndMovingTheFaceIsNot) {
  for (double roll : {0.0, 10.0}) {
    SCOPED_TRACE(roll);
    DrawnFace face;
    face.roll_deg = roll;
    auto heights = [&](const DrawnFace& f) {
      const cv::Mat img = f.draw();
      const cv::Point2d a = (f.left_eye() - f.right_eye()) * (1.0 / f.eye_separation);
      const auto l = brow_height_per_es(img, f.left_eye(), a, f.eye_separation);
      const auto r = brow_height_per_es(img, f.right_eye(), a, f.eye_separation);
      EXPECT_TRUE(l && r);
      return cv::Point2d(l.value_or(-1), r.value_or(-1));
    };
    const cv::Point2d n = heights(face);
    // The arc's lower edge over the iris: 0.28 + 0.05 (the arc's height) − 0.02 (half its
    // thickness) ES above the eye, a little lower towards the band's sides.
    EXPECT_NEAR(n.x, 0.30, 0.02);
    EXPECT_NEAR(n.y, 0.30, 0.02);
    for (double up_px : {5.0, -3.0}) {
      DrawnFace raised = face;
      raised.brow_raise = up_px;
      const cv::Point2d h = heights(raised);
      EXPECT_NEAR(h.x - n.x, up_px / face.eye_separation, 0.01) << up_px;
      EXPECT_NEAR(h.y - n.y, up_px / face.eye_separation, 0.01) << up_px;
    }
    DrawnFace moved = face;
    moved.head_centre += cv::Point2d(30, 20);
    const cv::Point2d m = heights(moved);
    EXPECT_NEAR(m.x, n.x, 0.01);
    EXPECT_NEAR(m.y, n.y, 0.01);
    DrawnFace nearer = face;
    // ES 80: the drawn brow's integer sizes (arc height, thickness) keep their ES there.
    nearer.eye_separation = 80;
    nearer.head_axes = cv::Size(100, 127);
    nearer.feature_dy = -20;
    const cv::Point2d s = heights(nearer);
    EXPECT_NEAR(s.x, n.x, 0.015);
    EXPECT_NEAR(s.y, n.y, 0.015);
  }
}

// The rule by hand: the first frame with both readings is the neutral one; AU2 on at
// +0.05, held down to +0.03; AU4 on at −0.04, held up to −0.025; a frame without both
// readings holds the last state.
TEST(BrowTracker, NeutralFrameAndHysteresisByHand) {
  BrowTracker t;
  BrowReading r = t.push(0.36, std::nullopt);  // one brow only: not the neutral frame
  EXPECT_FALSE(r.calibrated || r.measured || r.au2 || r.au4);
  EXPECT_FALSE(t.neutral_per_es());
  r = t.push(0.31, 0.32);
  ASSERT_TRUE(r.calibrated && r.measured);
  ASSERT_TRUE(t.neutral_per_es());
  EXPECT_DOUBLE_EQ(t.neutral_per_es()->x, 0.31);
  EXPECT_DOUBLE_EQ(t.neutral_per_es()->y, 0.32);
  EXPECT_DOUBLE_EQ(r.raise_per_es, 0.0);
  // Each brow against its own neutral, the mean of the two.
  EXPECT_NEAR(t.push(0.33, 0.36).raise_per_es, 0.5 * (0.02 + 0.04), 1e-12);
  auto push = [&](double raise) { return t.push(0.31 + raise, 0.32 + raise); };
  EXPECT_FALSE(push(0.049).au2);
  EXPECT_TRUE(push(0.051).au2);
  EXPECT_TRUE(push(0.031).au2);  // held above the off margin
  r = t.push(std::nullopt, 0.2);  // no reading: the state holds
  EXPECT_FALSE(r.measured);
  EXPECT_TRUE(r.au2);
  EXPECT_FALSE(push(0.029).au2);
  EXPECT_FALSE(push(-0.039).au4);
  EXPECT_TRUE(push(-0.041).au4);
  EXPECT_TRUE(push(-0.026).au4);
  EXPECT_FALSE(push(-0.024).au4);
  EXPECT_FALSE(push(-0.024).au2);
  // A given neutral replaces the first reading.
  BrowTracker p;
  p.set_neutral(0.3, 0.3);
  EXPECT_TRUE(p.push(0.36, 0.36).au2);
}

}  // namespace
}  // namespace faceover::tracker
