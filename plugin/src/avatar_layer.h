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

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "faceover/anim/fap_frame.h"
#include "faceover/model/head.h"
#include "faceover/puppet/weights.h"
#include "faceover/render/renderer.h"
#include "params.h"
#include "placement.h"

namespace faceover::plugin {

struct AvatarAsset {
  std::string name;          ///< "generic" or the package folder
  model::Head head;          ///< rest pose; texture in the working space
  puppet::PuppetryWeights weights;  ///< how the skin follows the FDPs (paper §3.2.5)
  HeadGeometry geometry;
  /// Per part of `head`, what the live layer draws: the dense mesh simplified onto its
  /// own vertices (render::simplify), deformed and shaded from the dense mesh. `mesh`
  /// holds only the vertices the simplified triangles use (in first-use order, with
  /// their uvs and rest positions and normals) and those triangles indexed onto them;
  /// `dense_vertex[i]` is live vertex i's index in the part's dense mesh. Each tick the
  /// posed positions and normals of those vertices are gathered into a copy, so the
  /// upload, the covered rectangle and the coverage read the ~5,600 vertices drawn, not
  /// the dense 36,000 (generic head).
  struct LivePart {
    render::Mesh mesh;
    std::vector<uint32_t> dense_vertex;
  };
  std::vector<LivePart> live;
  size_t triangles = 0, live_triangles = 0;  ///< dense and drawn, all parts
  float live_error_m = 0;  ///< how far the live surface may lie from the dense one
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
  /// The avatar drawn (the embedded generic head: the one the render thread built).
  const AvatarAsset* asset = nullptr;
  /// How many draws the GL context behind this tile had made before it: at least 1 for
  /// every tile render() returns (the warm-up's off-screen draw), so no tick pays for a
  /// context's first draw (shader compile, uploads: ~250 ms on llvmpipe).
  uint64_t context_draws_before = 0;
  /// Where the time went, microseconds (for bench_plugin and the debug log).
  struct Times {
    double deform_us = 0;    ///< FAPs -> vertex positions (puppet::Deformer) and the framing
    double render_us = 0;    ///< all of the renderer's work: the three below and the rest
    double draw_us = 0;      ///< GL clear, vertex uploads and draw until the rasteriser is done
    double resolve_us = 0;   ///< the multisample resolve (glBlitFramebuffer)
    double readback_us = 0;  ///< glReadPixels of the half target and the row flip
    size_t coverage_triangles = 0;  ///< drawn by the silhouette's coverage pass
    double colour_pass_us = 0;      ///< draw_us's parts (render::RenderTimes)
    double colour_readback_us = 0;
    double coverage_pass_us = 0;
  } times;
};

/// When render() may wait for an avatar to be made ready.
enum class WarmUpWait : uint32_t {
  /// Never (a live host): render() draws the avatar that is warm, and an avatar or a
  /// target still warming up shows from the first tick after it is ready.
  Never = 1,
  /// Always (lockstep, offline, benches): render() first waits for whatever is warming,
  /// so every run shows the same avatar on the same tick.
  Always = 2,
};

class RenderThread;

/// The avatar layer of one pipeline. Every avatar is made ready before it is drawn on
/// air: loaded, posed, its GL context opened, its mesh and texture uploaded and one
/// complete off-screen draw and readback made (the warm-up, on the thread and context
/// that will draw it live), so no tick pays for shader compiles and first uploads. The
/// same holds for a new avatar from set_asset() and for a change of the render target
/// (head_height, antialias, the method): the warm-up runs on a second render thread
/// with its own context while the current one stays on air, and the two are swapped
/// at the first render() after it is done.
class AvatarLayer {
 public:
  /// Starts the render thread and begins loading `asset` (nullptr = the embedded
  /// generic head), opening its GL context and warming it up for `settings`, without
  /// waiting.
  AvatarLayer(std::shared_ptr<const AvatarAsset> asset, std::string ocio_config, std::string working_space,
              FrameFormat frame, const Settings& settings = Settings::defaults(),
              WarmUpWait wait = WarmUpWait::Always);
  ~AvatarLayer();
  AvatarLayer(const AvatarLayer&) = delete;
  AvatarLayer& operator=(const AvatarLayer&) = delete;

  /// True once an avatar is warm (render() then draws it); false while the first one
  /// is still loading and warming up (a live host does not wait for it), and for good
  /// when it failed to (take_warm_up_error() says why).
  [[nodiscard]] bool ready();
  /// The antialiasing method of later renders (default Antialiasing::Silhouette; the
  /// `antialias` setting is its samples per axis). For bench_plugin's comparisons;
  /// waits until the avatar is warm with it.
  void set_antialiasing_method(render::Antialiasing method);
  /// Swaps in another avatar (nullptr = the embedded generic head) once it is warm; the
  /// current one is drawn until then (WarmUpWait::Never).
  void set_asset(std::shared_ptr<const AvatarAsset> asset);
  /// Renders the avatar for this tick's chain output with the current settings
  /// (placement, extra rotation, lighting, antialiasing); waits for the render thread.
  /// With WarmUpWait::Never and nothing warm yet the tile is empty (asset == nullptr).
  AvatarTile render(const anim::FapFrame& frame, const Settings& settings, glm::vec2 follow_offset_es);
  /// The reason an avatar or target failed to load or warm up (any avatar on air
  /// stays), once; empty when nothing failed since the last call.
  std::string take_warm_up_error();
  /// How many warm-ups have finished (for tests and the debug log).
  [[nodiscard]] uint64_t warm_ups() const { return warm_ups_; }

  struct State;
  struct Slot;

 private:
  /// What a render target (and so a GL context) is made for.
  struct TargetKey {
    double head_height = 0;
    int64_t antialias = 0;
    render::Antialiasing method = render::Antialiasing::Silhouette;
    bool operator==(const TargetKey&) const = default;
  };
  TargetKey key_of(const Settings& settings) const;
  void start_warm_up(std::shared_ptr<const AvatarAsset> asset, const TargetKey& key);
  void promote(bool wait);
  void reap(bool wait);

  std::string ocio_config_, working_space_;
  FrameFormat frame_;
  WarmUpWait wait_;
  render::Antialiasing method_ = render::Antialiasing::Silhouette;
  Settings settings_;                  // the latest settings (a warm-up's placement)
  std::unique_ptr<Slot> active_;       // the avatar on air, warm
  std::unique_ptr<Slot> pending_;      // the one warming up, if any
  std::vector<std::unique_ptr<Slot>> retired_;  // releasing their GL objects
  std::string warm_up_error_;
  uint64_t warm_ups_ = 0;
};

}  // namespace faceover::plugin
