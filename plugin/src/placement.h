// Where the avatar goes in the output frame and how it is lit: the pure arithmetic
// behind the placement and lighting parameters, kept apart from GL so it can be tested.
//
// The head is rendered into a box, not the whole frame: a perspective camera looks
// straight at the head's bounding sphere, the box's field of view just encloses that
// sphere (so any rotation stays inside it), and the box is then placed in the frame.
// Pixels may be non-square (pixel_aspect = pixel width / pixel height): the box has the
// same physical width and height, i.e. height / pixel_aspect pixels wide.
//
// Units: frame coordinates in pixels from the top-left, y down; placement in fractions
// of the frame; head geometry in the avatar's metres (MPEG-4 axes: +x the face's left,
// +y up, +z out of the face); rotations in radians (MPEG-4 signs: pitch down about +x,
// yaw to the face's left about +y, roll to the face's right about +z).
#pragma once

#include <array>
#include <cstdint>

#include <glm/glm.hpp>
#include <opencv2/core/types.hpp>

#include "faceover/model/head.h"
#include "faceover/render/renderer.h"

namespace faceover::plugin {

/// What placement needs to know of a head, measured once per avatar.
struct HeadGeometry {
  glm::vec3 centre{0.0f};      ///< centre of the bounding sphere of every part
  float radius_m = 0;          ///< radius of that sphere
  float height_m = 0;          ///< chin (FDP 2.1) to crown (FDP 11.4)
  glm::vec3 pivot{0.0f};       ///< top of the spine (FDP 7.1): the head rotates about it
  float eye_separation_m = 0;  ///< |3.5 - 3.6|: the follow mode's unit
};
HeadGeometry measure_head(const model::Head& head);

/// The placement parameters, in the units of docs/plugin.md.
struct Placement {
  double x = 0.5, y = 0.45;   ///< head centre in the frame, fractions (y down)
  double head_height = 0.4;   ///< chin-to-crown / frame height
  glm::vec2 offset_es{0.0f};  ///< follow offset in avatar eye separations (x right, y down in the frame)
};

/// The output frame.
struct FrameFormat {
  uint32_t width_px = 0, height_px = 0;
  double pixel_aspect = 1.0;  ///< width of a pixel / its height
};

/// Where the box goes and the camera that renders into it.
struct Framing {
  cv::Rect box;               ///< in the frame; may extend past its edges
  render::Camera camera;      ///< renders the head into a box.width x box.height target
};

/// The box and camera for `geometry` placed per `placement` in `frame`. The box's size
/// depends only on the head, the frame and head_height (so the render target can be
/// kept); its position is whole pixels, and the sub-pixel remainder is moved into the
/// projection so a head that follows the actor glides rather than steps.
Framing frame_head(const HeadGeometry& geometry, const Placement& placement, const FrameFormat& frame);

/// The part of the box the head covers this tick, in frame pixels: every vertex of
/// `meshes` (the parts drawn) projected through `framing` and `model`, widened by
/// `margin_px` (the antialiased edge), clipped to the box and to the frame. Empty when
/// nothing shows.
cv::Rect covered_rect(const std::vector<const render::Mesh*>& meshes, const Framing& framing, const glm::mat4& model,
                      const FrameFormat& frame, int margin_px = 2);

/// The same view rendered into `sub` (a rectangle inside framing.box) alone: the
/// projection is narrowed so `sub` fills the target, pixel for pixel as before.
Framing crop(const Framing& framing, const cv::Rect& sub);

/// The head's rotation about its pivot for head_pitch/yaw/roll (FAPs 48, 49, 50, in
/// AU = 1e-5 rad) plus the extra rotation, as a model matrix.
glm::mat4 head_rotation(const HeadGeometry& geometry, float fap48_au, float fap49_au, float fap50_au,
                        double extra_pitch_rad, double extra_yaw_rad, double extra_roll_rad);

/// Key, fill and ambient as the renderer takes them (directions in the camera's view
/// space: the camera looks down -z, +x is the frame's right, +y up). Azimuth is measured
/// from the camera towards the frame's left; the fill comes from the mirrored azimuth
/// and half the elevation.
struct StudioLight {
  glm::vec3 key_direction{0.0f, 0.0f, 1.0f};   ///< towards the key light, unit
  float key_intensity = 1;
  glm::vec3 fill_direction{0.0f, 0.0f, 1.0f};  ///< towards the fill light, unit
  float fill_intensity = 0.35f;
  float ambient = 0.15f;
};
StudioLight studio_light(double key_intensity, double key_azimuth_deg, double key_elevation_deg,
                         double fill_intensity, double ambient);

}  // namespace faceover::plugin
