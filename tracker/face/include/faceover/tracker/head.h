// faceover/tracker/head.h — the sides of the head (Prometheus §3.1) and the six regions
// of Fig. 6 that the expression detectors look at.
//
// Head sides: a horizontal sample across the forehead (`forehead_offset_per_es` eye
// separations above the bridge of the nose), scanned outwards from the bridge to the
// extent of skin-coloured pixels. A run of up to `max_gap_px` non-skin pixels is
// tolerated (noise, a strand of hair); the scan stops `max_half_width_per_es` eye
// separations out at most.
// Threading: free functions, reentrant.
#pragma once

#include <opencv2/core.hpp>

#include "faceover/tracker/skin.h"

namespace faceover::tracker {

struct HeadSides {
  double left_x_px = 0;   ///< side at the image's left (smaller x): the paper's LH
  double right_x_px = 0;  ///< side at the image's right
  double scan_y_px = 0;   ///< row of the forehead sample
  double width_px() const { return right_x_px - left_x_px; }
};

struct HeadSideScan {
  double forehead_offset_per_es = 0.7;
  double max_half_width_per_es = 1.6;
  int max_gap_px = 2;
};

/// Scans outwards from `bridge_px` along the row `bridge.y − offset·ES`.
HeadSides find_head_sides(const cv::Mat& bgr, const SkinModel& skin, cv::Point2d bridge_px,
                          double eye_separation_px, const HeadSideScan& scan = {});

/// The six regions of Fig. 6, in source pixels, clipped to the frame.
struct FaceRegions {
  cv::Rect forehead, brow, nose, mouth, left_crows_feet, right_crows_feet;
};

/// Regions from the eyes and the head sides (axis-aligned; the paper finds them
/// "generally tolerant to weak estimates of pose"). Proportions are in eye separations
/// (ES) from the bridge of the nose BN:
///   forehead: x over the eyes ±0.2 ES, y from BN.y−1.05 ES to BN.y−0.5 ES
///   brow (glabella): BN.x ± 0.25 ES, y from BN.y−0.5 ES to BN.y−0.05 ES
///   nose: BN.x ± 0.3 ES, y from BN.y+0.1 ES to BN.y+0.55 ES
///   mouth: BN.x ± 0.75 ES, y from BN.y+0.75 ES to BN.y+1.6 ES
///   crow's-feet: 0.3 to 0.75 ES outwards of each eye, y eye−0.2 ES to eye+0.35 ES,
///                kept inside the head sides
FaceRegions make_regions(cv::Point2d left_eye_px, cv::Point2d right_eye_px, const HeadSides& sides,
                         cv::Size frame_size);

}  // namespace faceover::tracker
