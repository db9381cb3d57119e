// Conversions against pixels whose true colour is known independently: uniform colour
// patches mosaicked by hand for Bayer, and the BT.601 video-range equations for YUV.
#include "faceover/capture/convert.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "faceover/support/error.h"

namespace faceover::capture {
namespace {

struct Rgb {
  int r, g, b;
};

// A WxH mosaic of a uniform colour; `layout` is the first 2x2 block, row-major, e.g. "RGGB".
std::vector<uint8_t> mosaic(const char* layout, Rgb colour, int width, int height) {
  std::vector<uint8_t> data(static_cast<std::size_t>(width * height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const char site = layout[(y % 2) * 2 + (x % 2)];
      data[static_cast<std::size_t>(y * width + x)] =
          static_cast<uint8_t>(site == 'R' ? colour.r : site == 'G' ? colour.g : colour.b);
    }
  return data;
}

void expect_interior_is(const cv::Mat& bgr, Rgb colour, int tolerance) {
  ASSERT_EQ(bgr.type(), CV_8UC3);
  for (int y = 2; y < bgr.rows - 2; ++y)
    for (int x = 2; x < bgr.cols - 2; ++x) {
      const cv::Vec3b px = bgr.at<cv::Vec3b>(y, x);
      ASSERT_NEAR(px[0], colour.b, tolerance) << "B at " << x << "," << y;
      ASSERT_NEAR(px[1], colour.g, tolerance) << "G at " << x << "," << y;
      ASSERT_NEAR(px[2], colour.r, tolerance) << "R at " << x << "," << y;
    }
}

TEST(CaptureConvert, BayerPatternsDemosaicUniformPatchesExactly) {
  const Rgb colour{200, 100, 50};
  const std::array<std::pair<PixelFormat, const char*>, 4> cases{{{PixelFormat::BayerRG8, "RGGB"},
                                                                   {PixelFormat::BayerGB8, "GBRG"},
                                                                   {PixelFormat::BayerGR8, "GRBG"},
                                                                   {PixelFormat::BayerBG8, "BGGR"}}};
  for (const auto& [format, layout] : cases) {
    SCOPED_TRACE(pixel_format_name(format));
    const auto data = mosaic(layout, colour, 16, 12);
    cv::Mat bgr;
    convert_to_bgr(format, data.data(), data.size(), 16, 12, 0, bgr);
    EXPECT_EQ(bgr.size(), cv::Size(16, 12));
    expect_interior_is(bgr, colour, 0);
  }
}

TEST(CaptureConvert, WrongBayerLayoutWouldBeDetected) {
  // Guards the test itself: decoding an RGGB mosaic as BGGR must not give the colour.
  const auto data = mosaic("RGGB", {200, 100, 50}, 16, 12);
  cv::Mat bgr;
  convert_to_bgr(PixelFormat::BayerBG8, data.data(), data.size(), 16, 12, 0, bgr);
  EXPECT_NE(bgr.at<cv::Vec3b>(6, 8)[2], 200);
}

// BT.601 video range, the equations OpenCV's YUV decoders implement.
Rgb bt601(int y, int u, int v) {
  const double c = 1.164 * (y - 16), d = u - 128, e = v - 128;
  auto clamp = [](double value) { return static_cast<int>(std::clamp(std::lround(value), 0L, 255L)); };
  return {clamp(c + 1.596 * e), clamp(c - 0.392 * d - 0.813 * e), clamp(c + 2.017 * d)};
}

constexpr std::array<std::array<int, 3>, 5> kYuv{{{235, 128, 128}, {16, 128, 128}, {81, 90, 240}, {145, 54, 34}, {41, 240, 110}}};

TEST(CaptureConvert, Uyvy422MatchesBt601) {
  for (const auto& [y, u, v] : kYuv) {
    std::vector<uint8_t> data;
    for (int i = 0; i < 4 * 4; ++i) data.insert(data.end(), {uint8_t(u), uint8_t(y), uint8_t(v), uint8_t(y)});
    cv::Mat bgr;
    convert_to_bgr(PixelFormat::Yuv422, data.data(), data.size(), 8, 4, 0, bgr);
    expect_interior_is(bgr, bt601(y, u, v), 2);
  }
}

TEST(CaptureConvert, YuyvMatchesBt601) {
  for (const auto& [y, u, v] : kYuv) {
    std::vector<uint8_t> data;
    for (int i = 0; i < 4 * 4; ++i) data.insert(data.end(), {uint8_t(y), uint8_t(u), uint8_t(y), uint8_t(v)});
    cv::Mat bgr;
    convert_to_bgr(PixelFormat::Yuyv, data.data(), data.size(), 8, 4, 0, bgr);
    expect_interior_is(bgr, bt601(y, u, v), 2);
  }
}

TEST(CaptureConvert, Nv12WithRowPaddingMatchesBt601) {
  const int width = 8, height = 6, stride = 12;
  for (const auto& [y, u, v] : kYuv) {
    std::vector<uint8_t> data(static_cast<std::size_t>(stride * (height + height / 2)), 0xEE);  // padding junk
    for (int row = 0; row < height; ++row)
      std::fill_n(data.begin() + row * stride, width, static_cast<uint8_t>(y));
    for (int row = 0; row < height / 2; ++row)
      for (int x = 0; x < width; x += 2) {
        data[static_cast<std::size_t>((height + row) * stride + x)] = static_cast<uint8_t>(u);
        data[static_cast<std::size_t>((height + row) * stride + x + 1)] = static_cast<uint8_t>(v);
      }
    cv::Mat bgr;
    convert_to_bgr(PixelFormat::Nv12, data.data(), data.size(), width, height, stride, bgr);
    EXPECT_EQ(bgr.size(), cv::Size(width, height));
    expect_interior_is(bgr, bt601(y, u, v), 2);
  }
}

TEST(CaptureConvert, Mono8RespectsStrideAndExpandsToThreeChannels) {
  const int width = 5, height = 3, stride = 8;
  std::vector<uint8_t> data(static_cast<std::size_t>(stride * height), 0xFF);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) data[static_cast<std::size_t>(y * stride + x)] = static_cast<uint8_t>(10 * y + x);
  cv::Mat bgr;
  convert_to_bgr(PixelFormat::Mono8, data.data(), data.size() - (stride - width), width, height, stride, bgr);
  ASSERT_EQ(bgr.size(), cv::Size(width, height));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) EXPECT_EQ(bgr.at<cv::Vec3b>(y, x), cv::Vec3b::all(static_cast<uint8_t>(10 * y + x)));
}

TEST(CaptureConvert, Rgb8SwapsToBgr) {
  const std::vector<uint8_t> data{1, 2, 3, 4, 5, 6};
  cv::Mat bgr;
  convert_to_bgr(PixelFormat::Rgb8, data.data(), data.size(), 2, 1, 0, bgr);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(3, 2, 1));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(6, 5, 4));
}

TEST(CaptureConvert, MjpegDecodesAndCorruptJpegIsAnError) {
  const cv::Mat patch(16, 24, CV_8UC3, cv::Scalar(40, 120, 220));
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", patch, jpeg, {cv::IMWRITE_JPEG_QUALITY, 100}));
  cv::Mat bgr;
  convert_to_bgr(PixelFormat::Mjpeg, jpeg.data(), jpeg.size(), 24, 16, 0, bgr);
  expect_interior_is(bgr, {220, 120, 40}, 3);
  EXPECT_THROW(convert_to_bgr(PixelFormat::Mjpeg, jpeg.data(), jpeg.size(), 32, 16, 0, bgr), Error);
  std::vector<uint8_t> junk(200, 0x5A);
  EXPECT_THROW(convert_to_bgr(PixelFormat::Mjpeg, junk.data(), junk.size(), 0, 0, 0, bgr), Error);
}

TEST(CaptureConvert, GeometryErrorsNameFormatAndNumbers) {
  std::vector<uint8_t> data(100);
  cv::Mat bgr;
  try {
    convert_to_bgr(PixelFormat::Rgb8, data.data(), data.size(), 10, 10, 0, bgr);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("RGB8 10x10 needs 300 bytes, got 100"), std::string::npos) << e.what();
  }
  EXPECT_THROW(convert_to_bgr(PixelFormat::BayerRG8, data.data(), data.size(), 9, 10, 0, bgr), Error);
  EXPECT_THROW(convert_to_bgr(PixelFormat::Yuyv, data.data(), data.size(), 5, 2, 0, bgr), Error);
  EXPECT_THROW(convert_to_bgr(PixelFormat::Mono8, data.data(), data.size(), 10, 10, 5, bgr), Error);
  EXPECT_THROW(convert_to_bgr(PixelFormat::Mono8, nullptr, 0, 10, 10, 0, bgr), Error);
}

}  // namespace
}  // namespace faceover::capture
