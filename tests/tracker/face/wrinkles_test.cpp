#include "faceover/tracker/wrinkles.h"

#include <gtest/gtest.h>

namespace faceover::tracker {
namespace {

TEST(Threshold, UpdateRuleBothBranches) {
  // t(n+1) = MeanScore + c when that exceeds t(n) ...
  EXPECT_DOUBLE_EQ(update_threshold(10.0, 9.0, 2.0, 0.95), 11.0);
  // ... otherwise t(n) · β.
  EXPECT_DOUBLE_EQ(update_threshold(12.0, 9.0, 2.0, 0.95), 11.4);
  EXPECT_DOUBLE_EQ(update_threshold(11.0, 9.0, 2.0, 0.95), 10.45);  // equal is not "exceeds"
}

TEST(Threshold, DetectorUpdatesOncePerIntervalOnTheIntervalMean) {
  WrinkleDetector d(20.0, 2.0, 0.95, 100);
  for (int i = 0; i < 99; ++i) EXPECT_FALSE(d.push(i % 2 ? 12.0 : 8.0));  // mean 10, below t = 20
  EXPECT_DOUBLE_EQ(d.threshold(), 20.0);
  d.push(10.0);                      // 100th score: mean 10 + 2 = 12 < 20 → decay
  EXPECT_DOUBLE_EQ(d.threshold(), 19.0);
  for (int i = 0; i < 100; ++i) d.push(18.0);  // mean 18 + 2 = 20 > 19 → raised
  EXPECT_DOUBLE_EQ(d.threshold(), 20.0);
  EXPECT_TRUE(d.push(20.5));
  EXPECT_FALSE(d.push(20.0));
}

TEST(Threshold, TooHighInitialThresholdDecaysGradually) {
  WrinkleDetector d(1000.0, 1.0, 0.95, 100);
  double expected = 1000.0;
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < 100; ++i) d.push(10.0);
    expected *= 0.95;
    EXPECT_NEAR(d.threshold(), expected, 1e-9);
  }
}

TEST(WrinkleScore, MeanSobelMagnitudeOfAStepEdge) {
  // A vertical step 0 | 100 in a 20-px-wide region: Sobel x gives 4 × 100 = 400 in the
  // two columns beside the step and 0 elsewhere, so the mean is 2 · 400 / 20 = 40.
  cv::Mat img(10, 20, CV_8UC1, cv::Scalar(0));
  img(cv::Rect(10, 0, 10, 10)).setTo(100);
  EXPECT_NEAR(wrinkle_score(img, {0, 0, 20, 10}), 40.0, 1e-9);
  const cv::Mat flat(10, 20, CV_8UC3, cv::Scalar(90, 120, 150));
  EXPECT_DOUBLE_EQ(wrinkle_score(flat, {0, 0, 20, 10}), 0.0);
}

TEST(WrinkleScore, StripesScoreHigherThanSmoothSkin) {
  cv::Mat smooth(40, 60, CV_8UC3, cv::Scalar(120, 150, 200)), lined = smooth.clone();
  for (int y = 4; y < 40; y += 6) lined.row(y).setTo(cv::Scalar(80, 100, 140));
  EXPECT_GT(wrinkle_score(lined, {0, 0, 60, 40}), wrinkle_score(smooth, {0, 0, 60, 40}) + 10);
}

TEST(WrinkleScore, IlluminationNormalisationCancelsAGain) {
  cv::Mat img(20, 30, CV_8UC1, cv::Scalar(100));
  for (int y = 2; y < 20; y += 5) img.row(y).setTo(160);
  const cv::Mat dim = img * 0.5;
  EXPECT_NEAR(wrinkle_score(dim, {0, 0, 30, 20}), 0.5 * wrinkle_score(img, {0, 0, 30, 20}), 1e-6);
  EXPECT_NEAR(wrinkle_score(dim, {0, 0, 30, 20}, 1.0, true), wrinkle_score(img, {0, 0, 30, 20}, 1.0, true), 1e-6);
}

TEST(WrinkleScore, BadInputScoresZero) {
  EXPECT_EQ(wrinkle_score(cv::Mat(), {0, 0, 5, 5}), 0.0);
  EXPECT_EQ(wrinkle_score(cv::Mat(10, 10, CV_32FC1), {0, 0, 5, 5}), 0.0);
  EXPECT_EQ(wrinkle_score(cv::Mat(10, 10, CV_8UC1), {20, 20, 5, 5}), 0.0);
  EXPECT_EQ(wrinkle_score(cv::Mat(10, 10, CV_8UC1), {0, 0, 2, 2}), 0.0);
}

}  // namespace
}  // namespace faceover::tracker
