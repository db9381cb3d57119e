// faceover/puppet/player.h — the offline .fap player behind `faceover-avatar animate`:
// a FAP stream (ours from faceover-animate / the plugin, or another MPEG-4 player's,
// e.g. Xface's) rendered frame by frame onto an avatar package, to EXR with timecode.
// The path for post-production and for checking a FAP stream without a camera.
//
// Each frame: pose_from_faps (standard FAPs in the avatar's FAPU) -> Deformer (or the
// vertex shader's GpuDeformation, PlayerOptions::deform) ->
// AvatarView with the same render::Lighting and antialiasing the live layer uses ->
// DIR/frame_NNNNNN.exr: RGBA half, premultiplied scene-linear in the working space,
// "faceover/colourSpace" naming it, timeCode + framesPerSecond from the timecode
// sidecar (<fap>.timecode.csv, as FapRecorder writes it) or, without one, counted from
// 00:00:00:00 at the .fap's fps. Optionally DIR/frame_NNNNNN.png through the display
// transform, for looking at.
//
// Camera: a perspective camera 1 m in front of the head (+z), framing the skin's
// height x 1.15 vertically, at the head's centre; or, for looking at the lips or lids,
// a close-up: the same camera aimed at one FDP (its neutral position) framing
// close_up_height_m vertically.
//
// Threading: one call at a time (it owns a Renderer). Errors: faceover::Error naming the
// file (and line) at fault; frames already written stay.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "faceover/anim/fap_file.h"
#include "faceover/model/package.h"
#include "faceover/puppet/gpu_deformation.h"
#include "faceover/puppet/weights.h"
#include "faceover/render/renderer.h"
#include "faceover/support/timecode.h"

namespace faceover::puppet {

struct PlayerOptions {
  int width_px = 1280;
  int height_px = 720;
  /// Antialiasing samples per axis, GL multisampling as the live layer (2 = its
  /// default: 4 samples per pixel).
  int supersample = 2;
  WeightMethod method = kDefaultWeightMethod;
  /// Where the vertices are posed (gpu_deformation.h): the CPU deformer or the vertex shader.
  DeformPath deform = kDefaultDeformPath;
  render::Lighting lighting;            ///< studio defaults
  std::string ocio_config;              ///< "" = $OCIO or the default config
  std::string working_space;            ///< "" = the config's scene_linear
  std::optional<std::filesystem::path> timecode_sidecar;  ///< "" = <fap>.timecode.csv if present
  bool write_png = false;
  /// When set, the camera frames this FDP's neutral position (e.g. "3.5", the left
  /// eyeball's centre, or "2.1") close_up_height_m high instead of the whole head.
  std::optional<std::string> close_up_fdp;
  float close_up_height_m = 0.04f;
};

struct PlayedFrame {
  int index = 0;
  Timecode timecode;
  std::filesystem::path exr;
};

/// Reads a FapRecorder timecode sidecar ("frame,timecode,rate,..." rows 0..N-1).
/// Throws faceover::Error "<file>:<line>: ..." for a bad header, row, frame number or
/// timecode, and when the row count is not `expected_frames`.
[[nodiscard]] std::vector<Timecode> read_timecode_sidecar(const std::filesystem::path& path, size_t expected_frames);

/// Plays `fap_path` onto `package` into `out_dir` (created). Returns the frames written.
std::vector<PlayedFrame> play_fap(const model::AvatarPackage& package, const std::filesystem::path& fap_path,
                                  const std::filesystem::path& out_dir, const PlayerOptions& options = {});

}  // namespace faceover::puppet
