// faceover/host/exr_output.h — one multi-part OpenEXR file per output frame.
//
// Layout (docs/vshost.md has the full table):
//   part 0 "composite": R, G, B, A half, the scene-linear composite in the working space;
//   part 1 "avatar":    R, G, B, A half, the (first) plugin's layer (premultiplied fill +
//                        alpha key); its EXR data window is the layer's data window (a
//                        single transparent pixel at 0,0 when the layer is empty or the
//                        plugin failed that tick), so a head costs what it covers;
//   part k "avatar<k>": the k-th plugin's layer, the same way, when vshost runs several.
// ZIP compression by default (vshost --exr-compression picks another lossless codec),
// scanline images, display window = the output size; the composite's data window is
// the whole frame. OpenEXR writes half channels only from half buffers, so float ones
// are converted first (convert_to_half: F16C), a layer inside its window only; a
// RGBA16F layer is written straight from its buffer.
// Every part carries the same standard attributes (timeCode and chromaticities must
// be identical across parts by the multi-part rules):
//   timeCode         Imf::TimeCode from Timecode::to_smpte_bcd() (drop-frame flag set
//                    for DF rates);
//   framesPerSecond  Imf::Rational(rate.num, rate.den), e.g. 30000/1001;
//   chromaticities   the working space's primaries and white (Rec.709/D65 for
//                    lin_rec709, AP1/ACES white for acescg, AP0 for aces2065_1);
//                    omitted, with a warning, for a working space it does not know;
// and pixelAspectRatio; and the tick's face record as custom attributes (each layer
// part its own plugin's record, the composite part the first's):
//   faceover.tracked (int 0/1), faceover.confidence (float), faceover.faps
//   (floatvector, 68 values, FAP n at index n-1, 0 where absent), faceover.fapMask
//   (string of 68 '0'/'1', character n-1 = FAP n present), faceover.fapu (floatvector,
//   5), faceover.latencyFrames (int), faceover.sourceTimestampNs and
//   faceover.sourceSequence (string, decimal: uint64 fits no EXR number type),
//   faceover.timecode (string, the face record's own timecode), plus
//   faceover.tick (string, decimal), faceover.layerComposited (int 0/1) and
//   faceover.pluginResult (string, e.g. "VSP_OK").
// Each file is written through faceover::write_file_atomic_with, so a reader never
// sees a torn EXR.
//
// Errors: faceover::Error naming the file. Thread-safe for distinct paths.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <vsp/vsp_plugin.h>

#include "faceover/host/image.h"
#include "faceover/host/layer.h"
#include "faceover/support/timecode.h"

namespace faceover::host {

/// CIE xy chromaticities of a colour space's primaries and white.
struct Chromaticities {
  float red_x, red_y, green_x, green_y, blue_x, blue_y, white_x, white_y;
};

/// The chromaticities of a known scene-linear space, matched case-insensitively
/// on the names common configs use ("lin_rec709", "Linear Rec.709 (sRGB)",
/// "lin_srgb", "acescg", "ACEScg", "ACES - ACEScg", "aces2065_1", "ACES2065-1", ...);
/// nullopt if unknown.
std::optional<Chromaticities> chromaticities_for(const std::string& colourspace);

/// The codecs worth choosing between: lossless none, rle, zips, zip, piz; lossy (DCT)
/// dwaa (32 lines a block), dwab (256).
enum class ExrCompression { none = 1, rle, zips, zip, piz, dwaa, dwab };

/// True for dwaa and dwab: the file is not the exact image.
bool exr_compression_is_lossy(ExrCompression c);

/// "none", "rle", "zips", "zip", "piz", "dwaa", "dwab" → the codec; throws faceover::Error listing them.
ExrCompression parse_exr_compression(const std::string& name);
const char* exr_compression_name(ExrCompression c);

/// Lets OpenEXR compress line blocks on `threads` worker threads (process-wide, 0 =
/// on the calling thread only). vshost sets it to the number of cores.
void set_exr_thread_count(int threads);

/// Everything the file for one tick records.
struct FrameRecord {
  uint64_t tick_index = 0;
  Timecode timecode;             ///< the tick's time address (and its rate)
  VspFaceFrame face{};           ///< as the plugin filled it (zeroed on failure)
  VspResult plugin_result = VSP_OK;
  bool layer_composited = false;
  /// --realtime only: the tick's output frame was dropped (writers behind), so no EXR
  /// or preview frame exists for it; the sidecar still gets its line, flagged.
  bool output_dropped = false;
};

/// "frame_%06d.exr" for tick `tick_index`.
std::string exr_frame_name(uint64_t tick_index);

/// One layer part: the buffer and its window, and the record of the plugin that wrote it.
struct ExrLayerPart {
  const Layer* layer = nullptr;
  const FrameRecord* record = nullptr;
};

/// Settings shared by every frame of a run.
struct ExrSettings {
  std::optional<Chromaticities> chromaticities;  ///< nullopt: attribute omitted
  ExrCompression compression = ExrCompression::zip;
  float pixel_aspect = 1.0f;
};

/// Writes the file at `path` atomically: the composite, then one part per layer (at
/// least one). Every buffer must have the composite's size.
/// `composite` nullptr (vshost --no-composite): the file holds only the layer parts.
/// The composite's window must be the whole frame.
void write_frame_exr(const std::filesystem::path& path, const Layer* composite,
                     const std::vector<ExrLayerPart>& layers, const ExrSettings& settings);

}  // namespace faceover::host
