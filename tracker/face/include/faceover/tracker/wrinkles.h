// faceover/tracker/wrinkles.h — wrinkle scores and the paper's adaptive bivalent
// detectors (Prometheus §3.1, after Lien et al.).
//
// Score: cv::Sobel in x and y on the grey region, |dx| + |dy| per pixel, averaged over
// the region. The paper sums; the mean is the sum divided by the region's area, which
// keeps the score comparable when the head moves towards or away from the camera (the
// region's area follows ES²). Regions are resized to the canonical working scale first.
//
// Threshold (one per AU):  t(n+1) = MeanScore + c   if MeanScore + c > t(n)
//                                 = t(n) · β        otherwise
// updated once per adjustment interval (default 100 frames) with MeanScore the mean
// score over that interval; β = 0.95. The AU is active (1) while score > t.
// Threading: a WrinkleDetector is a value, not thread-safe for concurrent mutation.
#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

namespace faceover::tracker {

/// Mean Sobel magnitude (|dx|+|dy|, 8-bit grey input) of `bgr(region_px)` after resizing
/// by `scale`. 0 for an empty region. With `normalise_illumination`, the grey region is
/// first divided by its mean (×128), so a global brightness change leaves it unchanged.
double wrinkle_score(const cv::Mat& bgr, cv::Rect region_px, double scale = 1.0,
                     bool normalise_illumination = false);

/// The threshold update, one step.
double update_threshold(double threshold, double mean_score, double c, double beta);

class WrinkleDetector {
 public:
  WrinkleDetector() = default;
  /// `c` is the paper's constant; `initial_threshold` t(0).
  WrinkleDetector(double initial_threshold, double c, double beta = 0.95, std::size_t interval_frames = 100);

  /// Feeds one score; returns the state (true = active) against the threshold in force
  /// for this frame; the threshold is updated after every `interval` scores.
  bool push(double score);

  double threshold() const { return threshold_; }
  double c() const { return c_; }
  double beta() const { return beta_; }
  std::size_t interval() const { return interval_; }
  bool initialised() const { return interval_ > 0; }

 private:
  double threshold_ = 0, c_ = 0, beta_ = 0.95;
  std::size_t interval_ = 0;
  double sum_ = 0;
  std::size_t count_ = 0;
};

}  // namespace faceover::tracker
