#include "faceover/capture/frame.h"

#include <gtest/gtest.h>

namespace faceover::capture {
namespace {

TEST(CapturePixelFormat, CanonicalNamesRoundTrip) {
  for (PixelFormat format : {PixelFormat::Mono8, PixelFormat::BayerRG8, PixelFormat::BayerGB8, PixelFormat::BayerGR8,
                             PixelFormat::BayerBG8, PixelFormat::Rgb8, PixelFormat::Bgr8, PixelFormat::Yuv422,
                             PixelFormat::Yuyv, PixelFormat::Nv12, PixelFormat::Mjpeg})
    EXPECT_EQ(parse_pixel_format(pixel_format_name(format)), format) << pixel_format_name(format);
}

TEST(CapturePixelFormat, AliasesAndCaseInsensitivity) {
  EXPECT_EQ(parse_pixel_format("uyvy"), PixelFormat::Yuv422);
  EXPECT_EQ(parse_pixel_format("YUV422"), PixelFormat::Yuv422);
  EXPECT_EQ(parse_pixel_format("yuy2"), PixelFormat::Yuyv);
  EXPECT_EQ(parse_pixel_format("YUV422_8"), PixelFormat::Yuyv);  // GenICam PFNC: YUYV order
  EXPECT_EQ(parse_pixel_format("MJPG"), PixelFormat::Mjpeg);
  EXPECT_EQ(parse_pixel_format("mono8"), PixelFormat::Mono8);
  EXPECT_FALSE(parse_pixel_format("Mono16").has_value());
  EXPECT_FALSE(parse_pixel_format("").has_value());
}

}  // namespace
}  // namespace faceover::capture
