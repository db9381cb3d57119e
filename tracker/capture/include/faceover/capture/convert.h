// faceover/capture/convert.h — device pixel layouts to the tracker's 8-bit BGR.
//
// All conversions are OpenCV's (cv::cvtColor, cv::demosaicing, cv::imdecode); this file
// only maps each PixelFormat onto the right OpenCV code and checks sizes. These are
// pixel-layout decodes, not colour-space transforms: the result is in the camera's own
// encoding, and any scene-referred colour management happens later through
// faceover::colour.
//
// Bayer: GenICam names a mosaic by its first two pixels of the first row; OpenCV names it
// by the second and third pixels of the second row, so GenICam BayerRG8 is OpenCV's
// "BayerBG" code. The mapping is checked against uniform colour patches in the tests.
// YUV (UYVY, YUYV, NV12): BT.601 video range, as OpenCV decodes it.
#pragma once

#include <cstddef>
#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "faceover/capture/frame.h"

namespace faceover::capture {

/// Bytes one packed row of `width_px` pixels takes in `format` (for NV12: the Y plane's
/// row). 0 for Mjpeg (compressed).
std::size_t packed_row_bytes(PixelFormat format, int width_px);

/// Bytes one whole uncompressed picture takes with rows `stride_bytes` apart (NV12: Y
/// plane plus half-height UV plane). 0 for Mjpeg.
std::size_t picture_bytes(PixelFormat format, int height_px, std::size_t stride_bytes);

/// Converts one delivered picture into `bgr_out` (reallocated only when its size/type
/// differ, so a caller can reuse the buffer). `stride_bytes` = 0 means tightly packed.
/// For Mjpeg, `size_bytes` is the JPEG's length and width/height are only checked
/// against the decoded picture when non-zero. Throws faceover::Error when the data is
/// too short for the geometry, the geometry is invalid for the format (odd widths for
/// 4:2:2, odd sizes for NV12 or Bayer) or a JPEG does not decode; the message names the
/// format and the numbers.
void convert_to_bgr(PixelFormat format, const uint8_t* data, std::size_t size_bytes,
                    int width_px, int height_px, std::size_t stride_bytes, cv::Mat& bgr_out);

}  // namespace faceover::capture
