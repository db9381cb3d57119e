// faceover/capture/frame.h — what every capture source delivers.
//
// A Frame is one picture from the face camera (or file), already converted to the one
// layout the tracker takes (8-bit BGR), plus where it came from: the pixel format and
// geometry the device delivered, the capture time on the host's monotonic clock and the
// device's own frame counter. Frames are plain values; `bgr` is a reference-counted
// cv::Mat, so copying a Frame is cheap and shares pixels (clone() to own a copy).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <opencv2/core/mat.hpp>

namespace faceover::capture {

/// Pixel layouts a device may deliver. Names follow GenICam's PixelFormat names where one
/// exists (see pixel_format_name); 0 is never valid.
enum class PixelFormat : uint32_t {
  Mono8 = 1,  ///< 8-bit luminance
  BayerRG8,   ///< 8-bit Bayer mosaic, first row R G R G…, second row G B G B…
  BayerGB8,   ///< first row G B…, second row R G…
  BayerGR8,   ///< first row G R…, second row B G…
  BayerBG8,   ///< first row B G…, second row G R…
  Rgb8,       ///< packed 8-bit R, G, B
  Bgr8,       ///< packed 8-bit B, G, R (OpenCV's own order; files deliver this)
  Yuv422,     ///< 4:2:2 packed U Y0 V Y1 (UYVY; GenICam YUV422_8_UYVY), BT.601 video range
  Yuyv,       ///< 4:2:2 packed Y0 U Y1 V (YUYV / YUY2; GenICam YUV422_8), BT.601 video range
  Nv12,       ///< 4:2:0 planar Y plane then interleaved U V plane, BT.601 video range
  Mjpeg,      ///< one JPEG image per frame (V4L2 MJPG)
};

/// The canonical name of a format ("Mono8", "BayerRG8", "RGB8", "BGR8", "YUV422_8_UYVY",
/// "YUV422_8", "NV12", "MJPEG").
std::string_view pixel_format_name(PixelFormat format);

/// Parses a format name, case-insensitively: the canonical names above plus the aliases
/// "UYVY", "YUV422" (both UYVY), "YUYV", "YUY2" (both YUYV), "MJPG", "RGB", "BGR", "Mono".
/// nullopt when the name is not known (the caller names the field in its error).
std::optional<PixelFormat> parse_pixel_format(std::string_view name);

/// How trustworthy a delivered frame's pixels are.
enum class FrameStatus : uint32_t {
  Ok = 1,      ///< every byte arrived
  Incomplete,  ///< the device/transport reported missing data; pixels may be partly stale.
               ///< Only delivered when OpenOptions::deliver_incomplete is set.
};

struct Frame {
  cv::Mat bgr;                    ///< CV_8UC3, BGR, continuous; Mono8 is expanded to 3 channels
  PixelFormat source_format{};    ///< what the device delivered before conversion
  int source_width_px = 0;        ///< the delivered picture's width before any resizing
  int source_height_px = 0;       ///< the delivered picture's height before any resizing
  std::size_t source_stride_bytes = 0;  ///< bytes per row as delivered (0 for compressed)
  /// Capture time on the host's CLOCK_MONOTONIC in ns (see docs/capture.md for how each
  /// source maps its clock). Lock-step file playback uses media time instead: frame
  /// index × frame period from 0, so offline runs are reproducible.
  uint64_t timestamp_ns = 0;
  /// Device frame id / driver sequence / file frame index. Strictly increasing within one
  /// connection; a gap means frames were dropped before they reached us. A device may
  /// restart its counter after a reconnect.
  uint64_t sequence = 0;
  FrameStatus status{};
};

}  // namespace faceover::capture
