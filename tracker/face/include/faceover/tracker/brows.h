// faceover/tracker/brows.h — beyond the paper (issue 12): AU2 (brows raised) and AU4
// (brows lowered) from where the brows are, instead of the paper's forehead and glabella
// wrinkle scores (wrinkles.h), which on low-resolution footage hardly move with the brows
// (docs/tracker.md, "The wrinkle AUs against the landmark proxies").
//
// The cue: per eye, a band of columns over the iris, resampled along the eye line
// (cv::warpAffine) so that roll does not change it; its rows are the distances above the
// iris, perpendicular to the eye line. The brow's lower edge is the row where the band's
// grey, smoothed (cv::GaussianBlur) and differentiated across the eye line (cv::Sobel),
// turns most strongly from dark (brow, above) to light (the skin between brow and lid,
// below). Its height above the iris, in eye separations (ES), is the brow height. The two
// eyes' heights, each relative to that eye's neutral height, give one raise; AU2 and AU4
// are the raise and the lowering with hysteresis (mouth.h Hysteresis), against margins
// set in ES before any tracker figure was read.
//
// Units: frame pixels in, ES out. Coordinates x right, y down.
// Threading: free functions, reentrant; a BrowTracker is a value, not thread-safe for
// concurrent mutation. Errors: nothing throws; odd input gives no reading (nullopt).
#pragma once

#include <optional>

#include <opencv2/core.hpp>

#include "faceover/tracker/mouth.h"

namespace faceover::tracker {

/// Where the brow's lower edge is looked for, in ES from the iris centre.
struct BrowSearch {
  /// Columns each side of the iris along the eye line: the brow's middle third, over the
  /// iris, where it is thick and not yet tapering towards the temple or the nose.
  double half_width_per_es = 0.12;
  /// Rows from this far above the iris (above the upper lid's lashes, ~0.1 ES: the iris's
  /// radius) ...
  double near_per_es = 0.14;
  /// ... to this far: a neutral brow's lower edge lies ~0.25–0.4 ES above the iris and a
  /// full raise adds ~0.15 ES (about 1 cm at ES ≈ 6.3 cm), below a fringe's edge.
  double far_per_es = 0.65;
  double working_es_px = 80;        ///< the band is resampled so that ES becomes this
  double blur_sigma_per_es = 0.015; ///< smoothing across rows before the derivative (≈ 1 px at ES 60)
  /// A weaker dark-to-light step (grey levels per working pixel, Sobel's 3-tap derivative
  /// ÷ 8, averaged over the band's columns) is no brow: skin texture or a shadowless frame.
  double min_step = 0.5;
};

/// The brow's lower edge above `iris_px`, perpendicular to the eye line (`along_unit`,
/// towards the subject's left eye, image right at roll 0), in ES (`eye_separation_px` >
/// 0), sub-pixel (a parabola through the strongest row and its neighbours). nullopt when
/// the band leaves the frame, the input is not 8-bit grey or BGR, or no step reaches
/// `min_step`.
std::optional<double> brow_height_per_es(const cv::Mat& bgr, cv::Point2d iris_px, cv::Point2d along_unit,
                                         double eye_separation_px, const BrowSearch& search = {});

/// How the brow heights become AU2/AU4, in ES relative to the neutral height (the first
/// frame where both brows were read, as the wrinkle detectors' t(0) is the neutral frame's).
struct BrowRule {
  /// AU2 on at ≥ +0.05 ES, off below +0.03; AU4 on at ≤ −0.04, off above −0.025. The on
  /// margins are the landmark proxies' (set before any tracker figure was read: about a
  /// third of a full raise); the 0.015–0.02 ES band is ~1 px at ES 50–60, the reading's
  /// jitter, so one noisy frame does not toggle the state.
  double raise_on_per_es = 0.05, raise_off_per_es = 0.03;
  double lower_on_per_es = 0.04, lower_off_per_es = 0.025;
};

/// One frame's brows.
struct BrowReading {
  bool measured = false;     ///< both brows were read this frame (else the state holds)
  bool calibrated = false;   ///< the neutral height is known
  double raise_per_es = 0;   ///< mean of both brows' heights minus their neutral ones (+ = up)
  bool au2 = false, au4 = false;
};

/// Per actor: the neutral brow heights and the AU2/AU4 hysteresis.
class BrowTracker {
 public:
  explicit BrowTracker(BrowRule rule = {});
  /// One frame's two heights (either nullopt when not read). The first frame with both
  /// readings is the neutral one (raise 0); a frame without both holds the last raise and
  /// state.
  BrowReading push(std::optional<double> left_per_es, std::optional<double> right_per_es);
  /// The neutral heights (x = the subject's left brow, y = the right), ES; nullopt before
  /// the first reading.
  std::optional<cv::Point2d> neutral_per_es() const { return neutral_; }
  /// Sets the neutral heights (e.g. an actor's calibration) instead of the first reading.
  void set_neutral(double left_per_es, double right_per_es) { neutral_ = cv::Point2d(left_per_es, right_per_es); }
  const BrowRule& rule() const { return rule_; }

 private:
  BrowRule rule_;
  std::optional<cv::Point2d> neutral_;
  Hysteresis raise_, lower_;
  BrowReading last_;
};

}  // namespace faceover::tracker
