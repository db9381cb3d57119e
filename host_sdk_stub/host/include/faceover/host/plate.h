// faceover/host/plate.h — the background plate under the plugin's layer.
//
// A plate is one of:
//   - nothing given: a generated neutral studio gradient (a cyclorama-like vertical
//     ramp from 18 % grey at the floor line to 5 % at the top, defined in
//     lin_rec709 and converted to the working space);
//   - an OpenEXR file (*.exr, read with OpenEXR's RgbaInputFile; first part);
//   - a still image OpenCV can read (PNG, JPEG, TIFF, ...; 8 or 16 bit);
//   - an image sequence: a printf pattern such as "plate_%04d.png" or
//     "plate_%04d.exr"; the first index is the lowest existing one in 0..9999 and
//     the sequence runs while files exist;
//   - a video OpenCV's videoio can decode (MP4, AVI, ...).
// Sequences and videos advance one frame per tick and loop at the end; a still
// holds. Pixels are read as display- or scene-referred values in `colourspace`
// (default srgb_texture for 8/16-bit images and video, lin_rec709 for EXR),
// converted to the working space by OCIO, resized (bilinear, in linear light) to
// the output size if needed, and made opaque (plates are backgrounds; any alpha in
// the file is ignored).
//
// Errors: faceover::Error naming the file: missing, undecodable, empty sequence, a
// frame that fails mid-run. Threading: one thread uses a Plate.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "faceover/colour/colour.h"
#include "faceover/host/image.h"

namespace faceover::host {

enum class PlateKind { generated = 1, exr_still, image_still, exr_sequence, image_sequence, video };

struct PlateSpec {
  std::optional<std::string> path;         ///< nullopt: the generated gradient
  std::optional<std::string> colourspace;  ///< nullopt: by file type, see above
};

/// The file type a plate path names, without opening it beyond what is needed.
/// Throws faceover::Error for a missing file.
PlateKind classify_plate(const std::string& path);

class Plate {
 public:
  virtual ~Plate() = default;
  [[nodiscard]] virtual PlateKind kind() const = 0;
  /// The plate's own size, before any resize.
  [[nodiscard]] virtual int native_width_px() const = 0;
  [[nodiscard]] virtual int native_height_px() const = 0;
  /// The colour space its pixels are read as.
  [[nodiscard]] virtual const std::string& colourspace() const = 0;
  /// The next frame in the working space at width x height, alpha 1.
  virtual const ImageRGBA& next(int width_px, int height_px) = 0;
};

/// Opens a plate; checks the colour space name against `config` (unknown → Error
/// listing the valid names). The generated plate's native size is 1280x720.
std::unique_ptr<Plate> open_plate(const PlateSpec& spec, const colour::ColourConfig& config,
                                  const std::string& working_space);

}  // namespace faceover::host
