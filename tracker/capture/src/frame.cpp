#include "faceover/capture/frame.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <utility>

namespace faceover::capture {
namespace {

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

}  // namespace

std::string_view pixel_format_name(PixelFormat format) {
  switch (format) {
    case PixelFormat::Mono8: return "Mono8";
    case PixelFormat::BayerRG8: return "BayerRG8";
    case PixelFormat::BayerGB8: return "BayerGB8";
    case PixelFormat::BayerGR8: return "BayerGR8";
    case PixelFormat::BayerBG8: return "BayerBG8";
    case PixelFormat::Rgb8: return "RGB8";
    case PixelFormat::Bgr8: return "BGR8";
    case PixelFormat::Yuv422: return "YUV422_8_UYVY";
    case PixelFormat::Yuyv: return "YUV422_8";
    case PixelFormat::Nv12: return "NV12";
    case PixelFormat::Mjpeg: return "MJPEG";
  }
  return "invalid";
}

std::optional<PixelFormat> parse_pixel_format(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, PixelFormat>, 21> kNames{{
      {"Mono8", PixelFormat::Mono8},          {"Mono", PixelFormat::Mono8},
      {"BayerRG8", PixelFormat::BayerRG8},    {"BayerGB8", PixelFormat::BayerGB8},
      {"BayerGR8", PixelFormat::BayerGR8},    {"BayerBG8", PixelFormat::BayerBG8},
      {"RGB8", PixelFormat::Rgb8},            {"RGB", PixelFormat::Rgb8},
      {"BGR8", PixelFormat::Bgr8},            {"BGR", PixelFormat::Bgr8},
      {"YUV422_8_UYVY", PixelFormat::Yuv422}, {"UYVY", PixelFormat::Yuv422},
      {"YUV422", PixelFormat::Yuv422},        {"YUV422_8", PixelFormat::Yuyv},
      {"YUYV", PixelFormat::Yuyv},            {"YUY2", PixelFormat::Yuyv},
      {"NV12", PixelFormat::Nv12},            {"MJPEG", PixelFormat::Mjpeg},
      {"MJPG", PixelFormat::Mjpeg},           {"RGB8Packed", PixelFormat::Rgb8},
      {"BGR8Packed", PixelFormat::Bgr8},
  }};
  for (const auto& [text, format] : kNames)
    if (iequals(text, name)) return format;
  return std::nullopt;
}

}  // namespace faceover::capture
