// faceover/tracker/mouth.h — the mouth by Lyons' inside-mouth classifier (Prometheus
// §3.1, Fig. 7) and the action units derived from its width and height.
//
// Pipeline (Fig. 7): classify every pixel of the mouth region (m = (r+g+b)/3; inside
// when m < 70 and g < m); apply one dilate and one erode (3×3, cv::dilate/cv::erode);
// take the horizontal and vertical distributions of mouth pixels (column and row
// counts) and, in each, the bounds of the peak that contains the mean location; width
// and height are those bounds' extents divided by the current eye separation. The
// feedback outline keeps, per column, the top- and bottom-most mouth pixels and is
// dilated once.
//
// AU mapping (our choice; the paper gives none, thresholds in docs/tracker.md):
//   AU26 jaw drop      : height ≥ jaw_drop_height
//   AU20 lip stretcher : width ≥ stretch_width (mouth opening pulled wide)
//   AU16 lip pucker    : an opening narrower than pucker_max_width with
//                        height ≥ pucker_min_height and height/width ≥ pucker_min_aspect
//   AU12 lip-corner pull (beyond the paper, issue 12; tracker.h Au12Source): the
//                        distance between the mouth corners (find_lip_corners), fed to
//                        the paper's adaptive detector (wrinkles.h) as its score
// Threading: free functions, reentrant.
#pragma once

#include <opencv2/core.hpp>

namespace faceover::tracker {

/// Lyons' classifier on 8-bit r, g, b.
bool lyons_inside_mouth(int r, int g, int b);
/// Lyons' classifier after scaling r, g, b by `gain` (> 0): m·gain < 70 and g < m.
bool lyons_inside_mouth_scaled(int r, int g, int b, double gain);

/// Bounds [first, last] (inclusive, in bins) of the run of bins > `floor` that contains
/// `mean_bin`; when that bin is itself at or below the floor, the nearest bin above it
/// is used. {-1, -1} when no bin is above the floor.
cv::Vec2i peak_bounds_containing(const std::vector<int>& distribution, double mean_bin, int floor = 0);

struct MouthThresholds {
  /// A distribution's peak is the run of bins above this fraction of its largest bin
  /// (our reading of "the peak"; 0 = any mouth pixel, the run of all non-empty bins).
  double peak_floor_fraction = 0.0;
  /// Beyond the paper: 0 applies Lyons' classifier to the camera's values as printed.
  /// > 0 first scales the region's r, g, b by reference / median(m) of the region, so
  /// that the region's typical (skin) brightness becomes this value; Lyons' constants then
  /// apply unchanged. g < m is scale-invariant; only m < 70 is affected.
  double normalise_to_m = 200;
  double open_height = 0.07;        ///< mouth counts as open (the truth test's open/closed)
  double jaw_drop_height = 0.16;    ///< AU26
  double stretch_width = 0.85;      ///< AU20
  double pucker_max_width = 0.45;   ///< AU16
  double pucker_min_height = 0.08;
  double pucker_min_aspect = 0.55;
};

struct MouthMeasurement {
  bool found = false;               ///< any inside-mouth pixel after the morphology
  double width = 0, height = 0;     ///< relative to the eye separation
  cv::Rect bounds_px;               ///< the peak bounds, source pixels
  cv::Point2d mean_px;              ///< mean location of mouth pixels, source pixels
  int pixel_count = 0;
  cv::Mat inside_mask;              ///< CV_8UC1 over the region, after dilate+erode
  cv::Mat outline_mask;             ///< CV_8UC1 over the region, Fig. 7's feedback image
  bool open = false;
  float au16 = 0, au20 = 0, au26 = 0;  ///< bivalent states 0/1
  float au16_intensity = 0, au20_intensity = 0, au26_intensity = 0;  ///< 0..1, linear in the measure
};

/// A bivalent state from a level with hysteresis: on when the level reaches `on_at`, off
/// only when it falls below `off_below` (≤ on_at), so a level hovering at one threshold
/// does not flicker.
class Hysteresis {
 public:
  Hysteresis(double on_at = 1, double off_below = 1) : on_at_(on_at), off_below_(off_below) {}
  bool push(double level) {
    on_ = on_ ? level >= off_below_ : level >= on_at_;
    return on_;
  }
  bool on() const { return on_; }
  /// New thresholds from the next push on; the state is kept.
  void set_thresholds(double on_at, double off_below) {
    on_at_ = on_at;
    off_below_ = off_below;
  }

 private:
  double on_at_, off_below_;
  bool on_ = false;
};

/// Per-actor AU26 thresholds from the mouth height of the neutral (closed) frame:
/// open at max(min_open, neutral + open_margin), closed below open − hysteresis.
struct MouthCalibrationRule {
  double min_open = 0.07;
  double open_margin = 0.05;
  double hysteresis = 0.03;
};
struct MouthThresholdPair {
  double open_height = 0, close_height = 0;
};
MouthThresholdPair calibrate_mouth(double neutral_height, const MouthCalibrationRule& rule = {});

/// The mouth corners (beyond the paper, issue 12): the ends of the dark line between the
/// lips. Lyons' classifier sees only the *inside* of an open mouth, so its width is 0 for a
/// closed-lipped smile; the line where the lips meet (or the opening, when they part) is
/// darker than the skin around it in every frame, open or closed, and the lip-corner pull
/// of AU12 moves its ends apart.
///
/// Method: a band in the eye line's frame (so roll does not change it) from `along_min`
/// to `along_max` ES across the bridge and `below_min` to `below_max` ES below it, resampled
/// by cv::warpAffine at `px_per_es` and smoothed (cv::GaussianBlur, `blur_px`). Per column
/// of the band, its depth is the column's median grey minus the darkest grey of the line
/// there. The line starts at the darkest row of the middle ±`centre_half_width` ES; from
/// there it is followed outwards column by column, its row moving at most `follow_rows`
/// per column, while its depth is at least `depth_fraction` × the middle's (gaps of up to
/// `gap_columns` crossed). Each corner is where the depth falls through that level,
/// interpolated between columns. No reading (found = false) when the middle is not darker
/// than `min_depth_grey` below its column median (no line: the band is off the face, or
/// flat), or when the line runs to the band's end on either side (a moustache, a beard's
/// edge or a shadow across the band: no corner is seen).
struct LipCornerSearch {
  double along_min = -0.75, along_max = 0.75;  ///< ES along the eye line, from the bridge
  double below_min = 0.7, below_max = 1.6;     ///< ES below the bridge, perpendicular to it
  double px_per_es = 80;                       ///< resampling: 0.0125 ES per band pixel
  double blur_px = 1.5;                        ///< Gaussian σ, band pixels
  double centre_half_width = 0.1;              ///< ES each side of the band's middle
  double depth_fraction = 0.4;                 ///< the line ends below this × the middle's depth
  double min_depth_grey = 5;                   ///< 8-bit grey levels
  int follow_rows = 2;                         ///< band rows per column
  int gap_columns = 2;
};
struct LipCorners {
  bool found = false;
  cv::Point2d right_px, left_px;  ///< subject's right corner (image left), left corner; frame pixels
  double width = 0;               ///< corner to corner along the eye line, eye separations
};
/// `right_eye_px`, `left_eye_px`: the subject's eye centres (frame pixels) that define the
/// eye line, the bridge (their midpoint) and the eye separation. Not found for an empty or
/// non-CV_8UC3 frame, or eyes less than 2 px apart.
LipCorners find_lip_corners(const cv::Mat& bgr, cv::Point2d right_eye_px, cv::Point2d left_eye_px,
                            const LipCornerSearch& search = {});

/// Measures the mouth inside `region_px` of a BGR frame. `eye_separation_px` > 0.
MouthMeasurement measure_mouth(const cv::Mat& bgr, cv::Rect region_px, double eye_separation_px,
                               const MouthThresholds& thresholds = {});

}  // namespace faceover::tracker
