// The avatar layer: the avatar's head, posed from the animation chain's output for the
// tick, rendered by faceover::render on the plugin's own render thread (its own EGL
// context; the host's GL state is never touched), placed in the output frame and keyed.
//
// An AvatarAsset is an avatar ready to draw: its head with the texture already in the
// host's working space (OCIO converts it once, here, never per frame) and the geometry
// placement needs. Assets are immutable and shared (the embedded generic head is built
// once per process).
//
// Threading: AvatarLayer is used from the host's thread (one call at a time); its GL
// work runs on its RenderThread. Errors: faceover::Error naming the file or stage.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "faceover/anim/fap_frame.h"
#include "faceover/model/head.h"
#include "faceover/puppet/weights.h"
#include "faceover/render/renderer.h"
#include "faceover/render/silhouette.h"
#include "params.h"
#include "placement.h"

namespace faceover::plugin {

struct AvatarAsset {
  std::string name;          ///< "generic" or the package folder
  model::Head head;          ///< rest pose; texture in the working space
  puppet::PuppetryWeights weights;  ///< how the skin follows the FDPs (paper §3.2.5)
  HeadGeometry geometry;
  /// Per part of `head`, the triangles the live layer draws: the dense mesh simplified
  /// onto its own vertices (render::simplify), deformed and shaded from the dense mesh.
  std::vector<std::vector<uint32_t>> live_indices;
  /// Per part, live_indices' triangle adjacency: the silhouette band of each tick's
  /// antialiasing coverage pass is found from it (render/silhouette.h).
  std::vector<render::TriangleAdjacency> live_adjacency;
  size_t triangles = 0, live_triangles = 0;  ///< dense and drawn, all parts
};

/// Loads the avatar package in `dir` ("" = the embedded generic head) with its texture
/// converted from the package's colour space into `working_space` of the OCIO config
/// `ocio_config`, and its puppetry weights of `weights` ("smooth" | "barycentric": the
/// package's file when it has them, else computed now). Throws faceover::Error naming
/// the file and the reason.
std::shared_ptr<const AvatarAsset> load_avatar(const std::string& dir, const std::string& ocio_config,
                                               const std::string& working_space, const std::string& weights);

/// One rendered avatar tile: premultiplied linear RGBA in the working space as half
/// floats (CV_16FC4, rows top first, as the renderer read it back), at `origin` in the
/// frame (the tile may extend past the frame's edges), with alpha = coverage; `tight`
/// is the part of the tile with non-zero alpha (tile coordinates).
struct AvatarTile {
  cv::Mat image;
  cv::Point origin;
  cv::Rect tight;
  /// Where the time went, microseconds (for bench_plugin and the debug log).
  struct Times {
    double deform_us = 0;    ///< FAPs -> vertex positions (puppet::Deformer) and the framing
    double render_us = 0;    ///< all of the renderer's work: the three below and the rest
    double draw_us = 0;      ///< GL clear, vertex uploads and draw until the rasteriser is done
    double resolve_us = 0;   ///< the multisample resolve (glBlitFramebuffer)
    double readback_us = 0;  ///< glReadPixels of the half target and the row flip
    double scan_us = 0;      ///< finding the covered rectangle
  } times;
};

class RenderThread;

class AvatarLayer {
 public:
  /// Starts the render thread and begins loading `asset` (nullptr = the embedded
  /// generic head) and opening its GL context there, without waiting.
  AvatarLayer(std::shared_ptr<const AvatarAsset> asset, std::string ocio_config, std::string working_space,
              FrameFormat frame);
  ~AvatarLayer();
  AvatarLayer(const AvatarLayer&) = delete;
  AvatarLayer& operator=(const AvatarLayer&) = delete;

  /// False while the avatar is still loading (a live host does not wait for it).
  [[nodiscard]] bool ready();
  /// The antialiasing method of later renders (default Antialiasing::Silhouette; the
  /// `antialias` setting is its samples per axis). For bench_plugin's comparisons.
  void set_antialiasing_method(render::Antialiasing method);
  /// Swaps in another avatar from the next render().
  void set_asset(std::shared_ptr<const AvatarAsset> asset);
  /// Renders the avatar for this tick's chain output with the current settings
  /// (placement, extra rotation, lighting, antialiasing); waits for the render thread.
  AvatarTile render(const anim::FapFrame& frame, const Settings& settings, glm::vec2 follow_offset_es);

  struct State;

 private:
  std::unique_ptr<RenderThread> thread_;
  std::unique_ptr<State> state_;  // touched only on the render thread
};

}  // namespace faceover::plugin
