// faceover/capture/spec.h — the one place a camera spec string is understood.
//
// Grammar:   <kind>:<target>[?<key>=<value>[&<key>=<value>…]]
//   gige:<device-id>      Aravis device id ("Aravis-Fake-GV01", "127.0.0.1", "Fake_1");
//   gige:                 the first GigE Vision camera found
//   v4l2:/dev/videoN      a V4L2 capture device node
//   file:<path>           a video file, an image sequence (printf pattern such as
//                         frames/frame_%04d.png) or a still image
// Options (each at most once):
//   width=<px> height=<px>   requested size (cameras: set on the device; files: resized)
//   fps=<frames/s>           cameras: requested frame rate; files: playback rate (image
//                            sequences and stills default to 25)
//   format=<name>            cameras only: pixel format to request (see parse_pixel_format)
//   mode=lockstep|realtime   files only: one frame per read() in order (default) or paced
//                            at the file's rate like a live camera
//   loop=0|1                 files only: start again at the end instead of ending
// The first '?' starts the options, so a path cannot contain '?'. Every error is a
// faceover::Error whose message quotes the whole spec and names the part at fault.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "faceover/capture/frame.h"

namespace faceover::capture {

enum class SourceKind : uint32_t {
  Gige = 1,  ///< GigE Vision (and Aravis' in-process Fake_N test cameras) through Aravis
  V4l2,      ///< a Video4Linux2 capture device
  File,      ///< a video file, image sequence or still, read through OpenCV
};

enum class PlaybackMode : uint32_t {
  Lockstep = 1,  ///< each read() returns the next frame at once; timestamps are media time
  Realtime,      ///< frames become due at the file's rate; late frames are skipped
};

/// What a source is asked to deliver; every field unset means "leave the device's own".
struct StreamSettings {
  std::optional<int> width_px;
  std::optional<int> height_px;
  std::optional<double> fps;
  std::optional<PixelFormat> format;

  /// These settings with every field that `changes` sets replaced by its value.
  [[nodiscard]] StreamSettings overridden_by(const StreamSettings& changes) const {
    StreamSettings out = *this;
    if (changes.width_px) out.width_px = changes.width_px;
    if (changes.height_px) out.height_px = changes.height_px;
    if (changes.fps) out.fps = changes.fps;
    if (changes.format) out.format = changes.format;
    return out;
  }
};

struct SourceSpec {
  SourceKind kind{};
  std::string target;  ///< device id (may be empty for gige:), device node or file path
  StreamSettings settings;
  PlaybackMode mode = PlaybackMode::Lockstep;  ///< files only
  bool loop = false;                           ///< files only
  std::string text;                            ///< the spec as given, for messages

  /// Parses a spec; throws faceover::Error naming the wrong part (kind, target, option
  /// name or value).
  static SourceSpec parse(std::string_view spec);

  /// The canonical text of this spec (kind, target and the options that are set).
  std::string to_string() const;
};

}  // namespace faceover::capture
