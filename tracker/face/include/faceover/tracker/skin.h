// faceover/tracker/skin.h — the paper's skin-pixel classifier (Prometheus §3.1).
//
// A pixel is skin when its distance in Y'CbCr to the mean of a sample is below a
// threshold. The sample is taken near the eyes the first time they are found; only
// pixels with r > g and r > b join it (the paper's RGB prefilter, which keeps hair,
// eyebrows and background out). Until a sample exists every pixel is skin, so that
// nothing that needs skin fails before the eyes are found (the paper's rule).
//
// Colour space: OpenCV's BT.601 full-range Y'CrCb on 8-bit BGR code values. This is a
// classifier feature space on the camera's code values, not a colour-managed
// conversion, so it does not go through faceover::colour.
// Threading: a SkinModel is a value; const methods are safe from any thread.
#pragma once

#include <opencv2/core.hpp>

namespace faceover::tracker {

/// The paper's RGB prefilter for the skin sample: r > g and r > b.
bool passes_skin_prefilter(const cv::Vec3b& bgr);

/// Mean and spread of a skin sample in Y'CbCr, and the classifier built on it.
class SkinModel {
 public:
  /// Not ready: every pixel is skin.
  SkinModel() = default;
  /// A ready model from explicit statistics (e.g. loaded from an ActorProfile).
  /// `mean_ycbcr` is (Y', Cb, Cr) in 8-bit code values; `max_distance` is in the
  /// same units after luma weighting.
  SkinModel(cv::Vec3d mean_ycbcr, double max_distance, double luma_weight);

  /// Builds the model from the pixels of `bgr(region)` that pass the prefilter.
  /// max_distance = max(min_distance, spread_k × RMS distance of the sample).
  /// Returns a not-ready model when fewer than `min_pixels` pass.
  static SkinModel sample(const cv::Mat& bgr, cv::Rect region, double luma_weight = 0.25,
                          double spread_k = 2.5, double min_distance = 12.0, int min_pixels = 30);

  bool ready() const { return ready_; }
  cv::Vec3d mean_ycbcr() const { return mean_; }
  double max_distance() const { return max_distance_; }
  double luma_weight() const { return luma_weight_; }

  /// Weighted Euclidean distance of one pixel's Y'CbCr to the mean:
  /// sqrt((w·ΔY')² + ΔCb² + ΔCr²).
  double distance(const cv::Vec3b& bgr) const;
  /// True when not ready, or when distance(bgr) <= max_distance.
  bool is_skin(const cv::Vec3b& bgr) const;
  /// Fraction of skin pixels in `bgr(region)` (1 when not ready; 0 for an empty region).
  double skin_fraction(const cv::Mat& bgr, cv::Rect region) const;
  /// 8-bit mask (255 = skin) of `bgr(region)`.
  cv::Mat mask(const cv::Mat& bgr, cv::Rect region) const;

 private:
  cv::Vec3d mean_{0, 0, 0};
  double max_distance_ = 0;
  double luma_weight_ = 0.25;
  bool ready_ = false;
};

}  // namespace faceover::tracker
