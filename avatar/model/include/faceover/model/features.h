// faceover/model/features.h — 3-D feature points from the two marked photos (paper
// §2.2), and the projection that maps head space back onto the photos (used to stamp
// the photos onto the head for the texture, §2.3).
//
// Construction (no camera calibration; both photos treated as orthographic):
//   1. Photo space, in front-photo pixels, y up: a front point is (xf, -yf); a side
//      point is (k * xs, k * -ys + oy) as (z, y), where k makes the forehead-to-chin
//      distance (11.1 to 2.1, the one feature found on both photos) equal on both,
//      and oy aligns the mid-point of that pair.
//   2. Face points take x, y from the front photo and z from the side; ear points
//      take x from the front and y, z from the side; the back of the skull (11.6,
//      side photo only) takes the midline's x and y, z from the side.
//   3. The face's left points mirror the right ones about the midline x0 (the mean
//      x of the midline points on the front photo).
//   4. One uniform scale and a translation (least squares over the 39 points) take
//      photo space onto the generic head: the "global scale" of the head.
//
// Threading: plain values. Errors: faceover::Error (via validate_markup).
#pragma once

#include <map>
#include <string>

#include <glm/glm.hpp>

#include "faceover/model/head.h"
#include "faceover/model/markup.h"

namespace faceover::model {

/// Head space (metres, generic-head frame) <-> the two photos' pixels.
struct PhotoProjection {
  float k_side_to_front = 1;  ///< side px -> front px
  float offset_y = 0;         ///< side y alignment in photo space
  float scale = 1;            ///< photo space (front px) -> metres
  glm::vec3 translation{0};   ///< head = scale * photo + translation

  [[nodiscard]] glm::vec3 photo_to_head(glm::vec3 photo) const { return scale * photo + translation; }
  [[nodiscard]] glm::vec3 head_to_photo(glm::vec3 head) const { return (head - translation) / scale; }
  /// Pixel position of a head-space point on the front photo (orthographic along z).
  [[nodiscard]] glm::vec2 front_px(glm::vec3 head) const;
  /// Pixel position on the side photo (orthographic along x; both sides of the head
  /// land on the one photo, the left mirrored).
  [[nodiscard]] glm::vec2 side_px(glm::vec3 head) const;
};

struct FeaturePoints {
  std::map<std::string, glm::vec3> photo_space;  ///< the 39, front-photo pixels, y up
  std::map<std::string, glm::vec3> head_space;   ///< the 39, scaled onto the generic head
  PhotoProjection projection;
};

/// Builds the 39 3-D feature points from a validated mark-up and fits them to the
/// generic head's FDPs (scale + translation). Validates the mark-up first.
FeaturePoints feature_points(const Markup& markup, const Head& generic, const std::string& source = "markup");

}  // namespace faceover::model
