// faceover/host/plate_lut.h — an 8/16-bit plate frame into the working space, baked
// from OCIO.
//
// Video and image-sequence plates arrive as 8-bit (or 16-bit) BGR frames, one per tick.
// Converting each through OCIO's CPU processor over full float frames costs tens of ms
// at 1080p on this machine, most of a 25 fps tick. An integer code has only 256 (65536)
// values per channel, so the transform is baked once from the processor itself:
// for channel c and code v, T_c[v] = processor(v / max · e_c) (e_c the unit vector of
// channel c, the other two channels 0), an RGB triple. A transform that is a per-channel
// curve followed by a matrix (every file → scene-linear conversion of the default config:
// the sRGB / Rec.709 curves, with or without a gamut matrix to ACEScg) is exactly
//   processor(r, g, b) = T_r[r] + T_g[g] + T_b[b] − 2 · processor(0, 0, 0),
// so apply() is three table rows and six additions per pixel (three look-ups when the
// transform is per-channel and maps 0 to 0, the default config's srgb_texture →
// lin_rec709). The construction checks that claim against the processor on 4096 random
// code triples plus the whole grey ramp; when any probe differs by more than half-float
// precision (2^-11 relative, 2^-24 absolute near 0) the table is not used and apply()
// runs the CPU processor (correct, slower), and why_not_baked() says why. The measured
// worst difference is max_probe_error() (the unit test and docs/vshost.md state it).
//
// Threading: immutable after construction; apply() is thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "faceover/colour/colour.h"
#include "faceover/host/image.h"

namespace faceover::host {

class PlateLut {
 public:
  /// Bakes `processor` (file colour space → working space) for `bits` = 8 or 16 codes.
  PlateLut(colour::Processor processor, int bits);

  [[nodiscard]] bool baked() const { return !table_.empty(); }
  [[nodiscard]] const std::string& why_not_baked() const { return why_not_; }
  /// The largest |table − processor| over the probes (0 for a per-channel transform).
  [[nodiscard]] float max_probe_error() const { return worst_; }
  [[nodiscard]] int bits() const { return bits_; }

  /// `codes`: `width` x `height` pixels of `channels` (1 = grey, 3 = BGR, 4 = BGRA:
  /// OpenCV's order) uint8_t (bits 8) or uint16_t (bits 16) codes, rows `row_bytes`
  /// apart → opaque RGBA float in the working space; `out` is resized to the frame.
  /// Throws faceover::Error for another channel count.
  void apply(const void* codes, int width, int height, int channels, std::size_t row_bytes, ImageRGBA& out) const;

 private:
  colour::Processor processor_;
  int bits_;
  bool diagonal_ = false;      // per-channel and processor(0) == 0: one float per code
  std::vector<float> table_;   // [c][code][rgb], processor(0) folded into channel 0's row
  std::string why_not_;
  float worst_ = 0.0f;
};

}  // namespace faceover::host
