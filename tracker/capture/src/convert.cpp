#include "faceover/capture/convert.h"

#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "faceover/support/error.h"

namespace faceover::capture {
namespace {

std::string geometry(PixelFormat format, int width_px, int height_px) {
  return std::string(pixel_format_name(format)) + " " + std::to_string(width_px) + "x" +
         std::to_string(height_px);
}

int bytes_per_pixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::Mono8:
    case PixelFormat::BayerRG8:
    case PixelFormat::BayerGB8:
    case PixelFormat::BayerGR8:
    case PixelFormat::BayerBG8:
    case PixelFormat::Nv12:
      return 1;
    case PixelFormat::Yuv422:
    case PixelFormat::Yuyv:
      return 2;
    case PixelFormat::Rgb8:
    case PixelFormat::Bgr8:
      return 3;
    case PixelFormat::Mjpeg:
      return 0;
  }
  return 0;
}

// The OpenCV code for each mosaic, named here by its first 2x2 block (R G / G B = RGGB).
int bayer_code(PixelFormat format) {
  switch (format) {
    case PixelFormat::BayerRG8: return cv::COLOR_BayerRGGB2BGR;
    case PixelFormat::BayerGB8: return cv::COLOR_BayerGBRG2BGR;
    case PixelFormat::BayerGR8: return cv::COLOR_BayerGRBG2BGR;
    case PixelFormat::BayerBG8: return cv::COLOR_BayerBGGR2BGR;
    default: return -1;
  }
}

}  // namespace

std::size_t packed_row_bytes(PixelFormat format, int width_px) {
  return static_cast<std::size_t>(bytes_per_pixel(format)) * static_cast<std::size_t>(width_px);
}

std::size_t picture_bytes(PixelFormat format, int height_px, std::size_t stride_bytes) {
  const auto rows = static_cast<std::size_t>(height_px);
  if (format == PixelFormat::Mjpeg) return 0;
  if (format == PixelFormat::Nv12) return stride_bytes * (rows + rows / 2);
  return stride_bytes * rows;
}

void convert_to_bgr(PixelFormat format, const uint8_t* data, std::size_t size_bytes,
                    int width_px, int height_px, std::size_t stride_bytes, cv::Mat& bgr_out) {
  if (data == nullptr || size_bytes == 0)
    throw Error("capture: empty " + std::string(pixel_format_name(format)) + " picture");

  if (format == PixelFormat::Mjpeg) {
    const cv::Mat encoded(1, static_cast<int>(size_bytes), CV_8UC1, const_cast<uint8_t*>(data));
    cv::Mat decoded = cv::imdecode(encoded, cv::IMREAD_COLOR);
    if (decoded.empty())
      throw Error("capture: MJPEG frame of " + std::to_string(size_bytes) +
                  " bytes does not decode as JPEG");
    if ((width_px != 0 && decoded.cols != width_px) || (height_px != 0 && decoded.rows != height_px))
      throw Error("capture: MJPEG frame decodes to " + std::to_string(decoded.cols) + "x" +
                  std::to_string(decoded.rows) + ", expected " + std::to_string(width_px) + "x" +
                  std::to_string(height_px));
    bgr_out = decoded;
    return;
  }

  if (width_px <= 0 || height_px <= 0)
    throw Error("capture: invalid picture size " + geometry(format, width_px, height_px));
  const std::size_t row = packed_row_bytes(format, width_px);
  if (stride_bytes == 0) stride_bytes = row;
  if (stride_bytes < row)
    throw Error("capture: " + geometry(format, width_px, height_px) + " stride " +
                std::to_string(stride_bytes) + " bytes is shorter than a row (" +
                std::to_string(row) + " bytes)");
  const bool is_bayer = bayer_code(format) >= 0;
  const bool is_422 = format == PixelFormat::Yuv422 || format == PixelFormat::Yuyv;
  if ((is_422 || is_bayer || format == PixelFormat::Nv12) && width_px % 2 != 0)
    throw Error("capture: " + geometry(format, width_px, height_px) + " needs an even width");
  if ((is_bayer || format == PixelFormat::Nv12) && height_px % 2 != 0)
    throw Error("capture: " + geometry(format, width_px, height_px) + " needs an even height");
  const std::size_t needed = picture_bytes(format, height_px, stride_bytes) -
                             (stride_bytes - row);  // the last row needs no padding
  if (size_bytes < needed)
    throw Error("capture: " + geometry(format, width_px, height_px) + " needs " +
                std::to_string(needed) + " bytes, got " + std::to_string(size_bytes));

  auto* pixels = const_cast<uint8_t*>(data);  // wrapped read-only; OpenCV never writes src
  switch (format) {
    case PixelFormat::Mono8: {
      const cv::Mat src(height_px, width_px, CV_8UC1, pixels, stride_bytes);
      cv::cvtColor(src, bgr_out, cv::COLOR_GRAY2BGR);
      return;
    }
    case PixelFormat::BayerRG8:
    case PixelFormat::BayerGB8:
    case PixelFormat::BayerGR8:
    case PixelFormat::BayerBG8: {
      const cv::Mat src(height_px, width_px, CV_8UC1, pixels, stride_bytes);
      cv::demosaicing(src, bgr_out, bayer_code(format), 3);
      return;
    }
    case PixelFormat::Rgb8: {
      const cv::Mat src(height_px, width_px, CV_8UC3, pixels, stride_bytes);
      cv::cvtColor(src, bgr_out, cv::COLOR_RGB2BGR);
      return;
    }
    case PixelFormat::Bgr8: {
      const cv::Mat src(height_px, width_px, CV_8UC3, pixels, stride_bytes);
      src.copyTo(bgr_out);
      return;
    }
    case PixelFormat::Yuv422: {
      const cv::Mat src(height_px, width_px, CV_8UC2, pixels, stride_bytes);
      cv::cvtColor(src, bgr_out, cv::COLOR_YUV2BGR_UYVY);
      return;
    }
    case PixelFormat::Yuyv: {
      const cv::Mat src(height_px, width_px, CV_8UC2, pixels, stride_bytes);
      cv::cvtColor(src, bgr_out, cv::COLOR_YUV2BGR_YUY2);
      return;
    }
    case PixelFormat::Nv12: {
      // OpenCV wants the two planes as one (h*3/2) x w single-channel image.
      const cv::Mat src(height_px + height_px / 2, width_px, CV_8UC1, pixels, stride_bytes);
      cv::cvtColor(src, bgr_out, cv::COLOR_YUV2BGR_NV12);
      return;
    }
    case PixelFormat::Mjpeg:
      break;
  }
  throw Error("capture: unsupported pixel format " + std::to_string(static_cast<uint32_t>(format)));
}

}  // namespace faceover::capture
