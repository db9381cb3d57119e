#include "faceover/tracker/skin.h"

#include <gtest/gtest.h>

namespace faceover::tracker {
namespace {

TEST(Skin, PrefilterIsRedAboveGreenAndBlue) {
  EXPECT_TRUE(passes_skin_prefilter({100, 150, 200}));   // BGR: r=200 > g=150, b=100
  EXPECT_FALSE(passes_skin_prefilter({100, 200, 200}));  // r == g
  EXPECT_FALSE(passes_skin_prefilter({220, 150, 200}));  // b > r
  EXPECT_FALSE(passes_skin_prefilter({50, 50, 50}));     // grey hair / background
}

TEST(Skin, NotReadyModelDeclaresEverythingSkin) {
  const SkinModel m;
  EXPECT_FALSE(m.ready());
  EXPECT_TRUE(m.is_skin({255, 0, 0}));
  const cv::Mat img(10, 10, CV_8UC3, cv::Scalar(255, 0, 0));
  EXPECT_DOUBLE_EQ(m.skin_fraction(img, {0, 0, 10, 10}), 1.0);
}

TEST(Skin, SampleMeanIsTheBT601YCbCrOfTheSkin) {
  const cv::Mat img(20, 20, CV_8UC3, cv::Scalar(100, 150, 200));
  const SkinModel m = SkinModel::sample(img, {0, 0, 20, 20});
  ASSERT_TRUE(m.ready());
  // By hand: Y' = .299·200 + .587·150 + .114·100 = 159.25;
  // Cb = 128 + .564·(100 − 159.25) = 94.58; Cr = 128 + .713·(200 − 159.25) = 157.05.
  EXPECT_NEAR(m.mean_ycbcr()[0], 159.25, 1.0);
  EXPECT_NEAR(m.mean_ycbcr()[1], 94.58, 1.0);
  EXPECT_NEAR(m.mean_ycbcr()[2], 157.05, 1.0);
  EXPECT_TRUE(m.is_skin({100, 150, 200}));
}

TEST(Skin, PrefilterKeepsNonSkinOutOfTheSample) {
  cv::Mat img(20, 20, CV_8UC3, cv::Scalar(100, 150, 200));
  img(cv::Rect(0, 0, 10, 20)).setTo(cv::Scalar(200, 120, 60));  // blue-ish: fails r > b
  const SkinModel m = SkinModel::sample(img, {0, 0, 20, 20});
  ASSERT_TRUE(m.ready());
  EXPECT_NEAR(m.mean_ycbcr()[0], 159.25, 1.0);
  EXPECT_FALSE(m.is_skin({200, 120, 60}));
  EXPECT_NEAR(m.skin_fraction(img, {0, 0, 20, 20}), 0.5, 1e-9);
}

TEST(Skin, DistanceIsWeightedEuclideanInYCbCr) {
  const SkinModel m({100, 128, 128}, 10, 0.5);
  // Grey 120 → Y' = 120, Cb = Cr = 128: distance = 0.5 × 20 = 10 → still skin (<=).
  EXPECT_NEAR(m.distance({120, 120, 120}), 10.0, 0.6);
  EXPECT_TRUE(m.is_skin({118, 118, 118}));
  EXPECT_FALSE(m.is_skin({140, 140, 140}));  // 0.5 × 40 = 20 > 10
}

TEST(Skin, MaskAgreesWithPerPixelClassifier) {
  cv::Mat img(16, 16, CV_8UC3);
  cv::randu(img, 0, 255);
  const SkinModel m({140, 110, 150}, 30, 0.25);
  const cv::Mat mask = m.mask(img, {0, 0, 16, 16});
  int disagree = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) disagree += (mask.at<uchar>(y, x) != 0) != m.is_skin(img.at<cv::Vec3b>(y, x));
  EXPECT_LE(disagree, 2);  // float vs 8-bit rounding at the boundary only
}

TEST(Skin, TooFewPixelsOrBadInputGivesNotReady) {
  const cv::Mat blue(20, 20, CV_8UC3, cv::Scalar(255, 0, 0));
  EXPECT_FALSE(SkinModel::sample(blue, {0, 0, 20, 20}).ready());
  EXPECT_FALSE(SkinModel::sample(cv::Mat(), {0, 0, 20, 20}).ready());
  const cv::Mat grey(20, 20, CV_8UC1, cv::Scalar(100));
  EXPECT_FALSE(SkinModel::sample(grey, {0, 0, 20, 20}).ready());
  EXPECT_FALSE(SkinModel::sample(blue, {100, 100, 5, 5}).ready());
}

}  // namespace
}  // namespace faceover::tracker
