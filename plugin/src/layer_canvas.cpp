#include "layer_canvas.h"

#include <cstring>

namespace faceover::plugin {

LayerCanvas::LayerCanvas(VspLayer& layer)
    : layer_(layer), data_window_(VSP_HAS_FIELD(&layer, VspLayer, data_height)) {}

std::string LayerCanvas::check(const VspLayer& layer, uint32_t width, uint32_t height, uint32_t format) {
  const uint32_t bpp = format == VSP_PIX_RGBA16F ? 8 : 16;
  if (layer.format != format)
    return std::string("the layer must be ") + (format == VSP_PIX_RGBA16F ? "RGBA16F" : "RGBA32F") +
           " as the instance was created with";
  if (layer.width != width || layer.height != height)
    return "the layer must be the instance size " + std::to_string(width) + "x" + std::to_string(height);
  if (layer.row_bytes < static_cast<int64_t>(layer.width) * bpp) return "the layer's row_bytes is too small";
  return "";
}

cv::Mat LayerCanvas::view(const cv::Rect& r) const {
  const int type = layer_.format == VSP_PIX_RGBA16F ? CV_16FC4 : CV_32FC4;
  cv::Mat all(static_cast<int>(layer_.height), static_cast<int>(layer_.width), type, layer_.pixels,
              static_cast<size_t>(layer_.row_bytes));
  return all(r);
}

void LayerCanvas::reset() {
  pending_.clear();
  union_ = cv::Rect();
  if (data_window_) {
    layer_.data_x = layer_.data_y = layer_.data_width = layer_.data_height = 0;
    return;
  }
  const size_t bytes = static_cast<size_t>(layer_.width) * (layer_.format == VSP_PIX_RGBA16F ? 8 : 16);
  for (uint32_t y = 0; y < layer_.height; ++y)
    std::memset(static_cast<char*>(layer_.pixels) + static_cast<int64_t>(y) * layer_.row_bytes, 0, bytes);
}

void LayerCanvas::put(const cv::Mat& rgba, cv::Point origin, float gain) {
  CV_Assert(rgba.type() == CV_32FC4 || rgba.type() == CV_16FC4);
  const cv::Rect bounds(0, 0, static_cast<int>(layer_.width), static_cast<int>(layer_.height));
  const cv::Rect dst = cv::Rect(origin, rgba.size()) & bounds;
  if (dst.empty()) return;
  const cv::Mat src = rgba(cv::Rect(dst.tl() - origin, dst.size()));
  union_ = union_.empty() ? dst : (union_ | dst);
  pending_.push_back({src, dst, gain});
}

void LayerCanvas::finish() {
  if (pending_.size() == 1) {
    cv::Mat dst = view(pending_[0].rect);
    const Pending& p = pending_[0];
    // A half tile into a half layer at unit gain is a plain copy.
    if (p.gain == 1.0f && p.src.type() == dst.type()) p.src.copyTo(dst);
    else p.src.convertTo(dst, dst.depth(), p.gain);
  } else if (pending_.size() > 1) {
    // The union has pixels no tile covers, which must read as transparent, and tiles
    // may overlap: clear it, then lay each tile over what is there (premultiplied over).
    if (data_window_) view(union_).setTo(cv::Scalar::all(0));
    for (const Pending& p : pending_) {
      cv::Mat dst = view(p.rect);
      cv::Mat under, src;
      dst.convertTo(under, CV_32F);
      p.src.convertTo(src, CV_32F);
      for (int y = 0; y < under.rows; ++y) {
        float* d = under.ptr<float>(y);
        const float* s = src.ptr<float>(y);
        for (int x = 0; x < 4 * under.cols; x += 4) {
          const float keep = 1.0f - s[x + 3] * p.gain;
          for (int c = 0; c < 4; ++c) d[x + c] = s[x + c] * p.gain + d[x + c] * keep;
        }
      }
      under.convertTo(dst, dst.depth());
    }
  }
  pending_.clear();
  if (data_window_) {
    layer_.data_x = static_cast<uint32_t>(union_.x);
    layer_.data_y = static_cast<uint32_t>(union_.y);
    layer_.data_width = static_cast<uint32_t>(union_.width);
    layer_.data_height = static_cast<uint32_t>(union_.height);
  }
}

}  // namespace faceover::plugin
