// Writing into the host's VspLayer: its format (RGBA32F, or RGBA16F from ABI 1.1), its
// stride, and its data window (1.1), in one place so every layer mode writes pixels the
// same way.
//
// A frame is built as: reset() (the layer is transparent from here on, whatever fails
// later), then put() for each premultiplied RGBA float tile, then finish(). With a 1.1
// host only the tiles' rectangles are written and the data window is set to their
// union (so a head covering a tenth of the frame costs a tenth to clear, read back and
// composite); with a 1.0 host (no data-window fields) every pixel is written.
//
// Threading: the host's thread, for one process() call. Errors: none thrown; a layer
// the plugin cannot write is refused by check() with a reason.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <vsp/vsp_plugin.h>

namespace faceover::plugin {

class LayerCanvas {
 public:
  explicit LayerCanvas(VspLayer& layer);

  /// "" when the plugin can write `layer` for an instance of `width` x `height` in
  /// `format`, else why not.
  static std::string check(const VspLayer& layer, uint32_t width, uint32_t height, uint32_t format);
  /// True when the host reads the data window (its VspLayer has the 1.1 fields).
  [[nodiscard]] bool has_data_window() const { return data_window_; }

  /// Makes the layer fully transparent: an empty data window (1.1) or every pixel
  /// cleared (1.0).
  void reset();
  /// Queues `rgba` (CV_32FC4 or CV_16FC4, premultiplied; it must stay valid until finish()) with
  /// its top-left corner at `origin` in the layer, every channel multiplied by `gain`;
  /// what falls outside the layer is dropped. A later tile goes over an earlier one.
  void put(const cv::Mat& rgba, cv::Point origin, float gain = 1.0f);
  /// Writes the tiles and sets the data window to their union (clearing any gap
  /// between them).
  void finish();

  /// The union of the rectangles written so far, clipped to the layer.
  [[nodiscard]] cv::Rect written() const { return union_; }

 private:
  cv::Mat view(const cv::Rect& r) const;
  VspLayer& layer_;
  bool data_window_ = false;
  struct Pending {
    cv::Mat src;
    cv::Rect rect;
    float gain;
  };
  std::vector<Pending> pending_;
  cv::Rect union_;
};

}  // namespace faceover::plugin
