// faceover/model/markup.h — the photo mark-up: 2-D positions of the feature points on
// the front and the (right) side photo, as the operator marked them (paper §2.1).
//
// The conformance uses 39 of the 84 MPEG-4 FDPs (conformance_fdps()): the midline
// points and the face's right-side points are MARKED, on both photos; the face's
// left-side points are MIRRORED from the right (paper §2.2), so an operator marks 24
// points on the side photo and 23 on the front (11.6, the back of the skull, cannot
// be seen from the front). Which 39 and why: docs/modelling.md.
//
// JSON (pixels, origin at the top-left of the image, x right, y down):
//   {
//     "format": "faceover-markup", "version": 1,
//     "colour_space": "srgb_texture",            // OCIO colour space of both photos
//     "front": {"image": "front.jpg", "width_px": 1200, "height_px": 1600,
//               "points": {"2.1": [612.5, 1401.0], "3.12": [480, 720], ...}},
//     "side":  {"image": "side.jpg", "width_px": 1200, "height_px": 1600,
//               "facing": "right",               // the face looks to the image's right
//               "points": {...}}
//   }
// "image" is informational (the CLI takes the photos by flag). The side photo is the
// face's RIGHT side, taken from the face's right, so the face looks towards the
// image's right edge ("facing": "right" is the only accepted value, written so the
// file says what it assumes).
//
// Threading: plain values and pure functions. Errors: faceover::Error naming the file
// (the `source` argument), the photo and the FDP at fault.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace faceover::model {

struct PhotoMarkup {
  std::string image;                          ///< file name as recorded (informational)
  int width_px = 0;
  int height_px = 0;
  std::map<std::string, glm::vec2> points_px; ///< FDP id -> pixel position
};

struct Markup {
  std::string colour_space = "srgb_texture";
  PhotoMarkup front;
  PhotoMarkup side;
};

/// The 39 FDPs the conformance uses, in a fixed order.
const std::vector<std::string>& conformance_fdps();
/// The 24 marked on the side photo (midline and the face's right side).
const std::vector<std::string>& side_marked_fdps();
/// The 23 marked on the front photo (the side's less 11.6).
const std::vector<std::string>& front_marked_fdps();
/// The 9 midline FDPs among them.
const std::vector<std::string>& midline_fdps();
/// Midline points marked on the side only (11.6): x is the midline's, y and z the side's.
const std::vector<std::string>& side_only_fdps();
/// The 3 ear FDPs marked (right ear): x from the front photo, y and z from the side.
const std::vector<std::string>& ear_fdps();

/// Parses and validates mark-up JSON text; `source` names it in errors.
Markup parse_markup(const std::string& json_text, const std::string& source);
/// Reads and parses a mark-up file (errors name the path).
Markup load_markup(const std::filesystem::path& path);
/// Writes the JSON form (pretty-printed); save_markup writes it atomically.
std::string markup_to_json(const Markup& markup);
void save_markup(const std::filesystem::path& path, const Markup& markup);

/// Checks a mark-up: every marked FDP present on its photos and nothing else, every
/// point inside its image, sizes positive, the front photo's right-side points on
/// the image's left of the midline, the side photo facing right (nose in front of
/// the ear), the forehead (11.1) above the chin (2.1) on both. Throws faceover::Error
/// naming `source`, the photo and the point.
void validate_markup(const Markup& markup, const std::string& source);

}  // namespace faceover::model
