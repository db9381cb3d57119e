// faceover/model/texture.h — the pelted head texture (paper §2.3) and texture I/O.
//
// The photos are stamped onto the conformed head and the head is rendered into its
// own texture space (the cylindrical unwrap, head.h) with faceover::render:
//   - the front photo is projected orthographically along z (u,v of a vertex are its
//     x,y scaled and offset onto the photo: PhotoProjection::front_px);
//   - the side photo is projected along x onto BOTH sides (the left mirrored: the
//     projection uses y,z only);
//   - each vertex has a front weight from its angle round the head's y axis: 1 inside
//     boundary - band/2, 0 outside boundary + band/2, smoothstep between; a triangle
//     interpolates its vertices' weights, so triangles that cross the boundary are
//     alpha-blended from the front to the side image (the "alpha band");
//   - each vertex's photo weight also falls to 0 where the photo it takes sees the
//     surface edge-on (|n.z| resp. |n.x| below ~0.3: a silhouette shows background);
//   - the photo texture is blended with the body texture (the generic head's own
//     texture, the neck and below) by a second weight that falls from 1 to 0 down
//     the neck; the body texture is first gain-matched to the photo skin in the
//     blend band so the join does not show. Eyeballs, teeth and tongue keep the
//     body texture.
// Everything is in the scene-linear working space: photos are converted on load from
// the mark-up's colour space through faceover::colour (OCIO).
//
// Threading: the functions create their own Renderer (EGL context); call from one
// thread at a time or pass distinct renderers. Errors: faceover::Error naming the
// file at fault.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "faceover/colour/colour.h"
#include "faceover/model/cancel.h"
#include "faceover/model/features.h"
#include "faceover/model/head.h"
#include "faceover/render/renderer.h"
#include "faceover/support/timecode.h"

namespace faceover::model {

struct TextureOptions {
  int size_px = 1024;
  float boundary_rad = 0.96f;  ///< 55 degrees from the front: where front meets side
  float band_rad = 0.35f;      ///< 20 degrees wide alpha band centred on the boundary
  float neck_blend_top_y = -0.125f;     ///< generic-head y (m) above which the photo is used fully
  float neck_blend_bottom_y = -0.175f;  ///< ... below which only the body texture is used
  CancelCheck cancel;  ///< pelted_texture(): polled between renders and every ~256k texels (cancel.h)
};

/// The front weight for a point at cylindrical angle `angle_rad` (see file comment).
float front_weight(float angle_rad, const TextureOptions& options);

/// Loads a photo (any format OpenCV reads) as RGBA float in the working space of
/// `config`, converting from `colour_space`. Throws faceover::Error naming the path.
ImageRGBA load_photo(const std::filesystem::path& path, const std::string& colour_space,
                         const colour::ColourConfig& config);

/// Builds the pelted texture for `conformed` (whose vertices correspond one to one
/// with `generic`'s, as conform() returns them). Photos in the working space.
ImageRGBA pelted_texture(const Head& conformed, const Head& generic, const ImageRGBA& front_photo,
                             const ImageRGBA& side_photo, const PhotoProjection& projection,
                             const TextureOptions& options = {});

/// Writes RGBA half-float OpenEXR (ZIP), atomically; `colour_space` is stored as a
/// string attribute "faceover/colourSpace"; a `timecode` goes into the standard
/// timeCode (SMPTE 12M, TV60 packing) and framesPerSecond attributes. Reads it back as
/// float RGBA (and the timecode, when asked and present).
void write_exr(const std::filesystem::path& path, const ImageRGBA& image, const std::string& colour_space,
               const std::optional<Timecode>& timecode = std::nullopt);
ImageRGBA read_exr(const std::filesystem::path& path, std::string* colour_space = nullptr,
                   std::optional<uint32_t>* timecode_bcd = nullptr);
/// read_exr of an EXR file's bytes held in memory; `name` is the file the errors name.
ImageRGBA read_exr_bytes(const std::string& bytes, const std::string& name, std::string* colour_space = nullptr,
                         std::optional<uint32_t>* timecode_bcd = nullptr);

}  // namespace faceover::model
