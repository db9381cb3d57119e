#include "avatar_layer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

#include "faceover/colour/colour.h"
#include "faceover/model/package.h"
#include "faceover/model/view.h"
#include "faceover/puppet/deformer.h"
#include "faceover/puppet/pose.h"
#include "faceover/render/simplify.h"
#include "faceover/support/error.h"
#include "render_thread.h"

namespace faceover::plugin {
namespace {

double since_us(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

// The live layer draws the dense mesh simplified to 12 % of its triangles (generic
// head: 73,396 dense, 10,144 drawn), never further than 0.25 mm from its surface (within
// half a pixel of the default head, 40 % of a 1080p frame: 0.5 x 0.238 m / 432 px =
// 0.28 mm; AvatarLayer.TheLiveMeshStaysWithinHalfAPixelOfTheDefaultHeadAt1080p); the
// openings' borders are kept exactly (render/simplify.h). llvmpipe's cost follows the
// triangles' summed edge length in 4x4-pixel blocks, not the shading
// (docs/performance.md). Left to the 0.25 mm bound alone the simplifier stops at 7,442
// triangles, which shows shading and texture facets around the eyes and nose at 2x
// (the bound is geometric; the uvs and normals interpolate over larger triangles); 12 %
// looks as the 25 % mesh did.
constexpr float kLiveTriangleFraction = 0.12f;
constexpr float kLiveMaxError_m = 0.00025f;

// The embedded generic head's texture is painted in the default config's scene-linear
// space (docs/modelling.md).
constexpr const char* kGenericTextureSpace = "lin_rec709";

// Building the generic head and its weights takes seconds; every instance in the
// process shares them.
const model::Head& generic_head() {
  static const model::Head head = model::generate_generic_head();
  return head;
}
const puppet::PuppetryWeights& generic_weights(puppet::WeightMethod method) {
  static std::mutex mutex;
  static std::map<puppet::WeightMethod, puppet::PuppetryWeights> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(method);
  if (it == cache.end()) {
    puppet::WeightOptions options;
    options.method = method;
    it = cache.emplace(method, puppet::compute_weights(generic_head(), options)).first;
  }
  return it->second;
}

puppet::WeightMethod weight_method(const std::string& name) {
  if (name.empty()) return puppet::kDefaultWeightMethod;
  const auto m = puppet::parse_weight_method(name);
  if (!m) throw Error("puppetry weights '" + name + "': not 'smooth' or 'barycentric'");
  return *m;
}

// The live vertices' attributes out of their dense mesh: positions and normals (each
// tick), and the uvs with `uvs` (once, at load: they never change).
void gather(const render::Mesh& dense, const std::vector<uint32_t>& dense_vertex, render::Mesh& live, bool uvs) {
  const size_t n = dense_vertex.size();
  live.positions.resize(n);
  live.normals.resize(dense.normals.empty() ? 0 : n);
  if (uvs) live.uvs.resize(dense.uvs.empty() ? 0 : n);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t v = dense_vertex[i];
    live.positions[i] = dense.positions[v];
    if (!live.normals.empty()) live.normals[i] = dense.normals[v];
    if (uvs && !live.uvs.empty()) live.uvs[i] = dense.uvs[v];
  }
}

std::shared_ptr<AvatarAsset> make_asset(std::string name, model::Head head, puppet::PuppetryWeights weights,
                                        const std::string& texture_space, const std::string& ocio_config,
                                        const std::string& working_space) {
  auto asset = std::make_shared<AvatarAsset>();
  asset->name = std::move(name);
  asset->head = std::move(head);
  asset->weights = std::move(weights);
  const auto config = colour::ColourConfig::load(ocio_config);
  const std::string working = working_space.empty() ? config.working_space() : working_space;
  if (texture_space != working) {
    ImageRGBA& t = asset->head.texture;
    config.processor(texture_space, working).apply(t.pixels.data(), t.width_px, t.height_px, 4);
  }
  asset->geometry = measure_head(asset->head);
  for (const model::HeadPart& part : asset->head.parts) {
    render::SimplifyResult simple = render::simplify(part.mesh, kLiveTriangleFraction, kLiveMaxError_m, asset->name);
    asset->live_error_m = std::max(asset->live_error_m, simple.error);
    AvatarAsset::LivePart live;
    std::vector<uint32_t> live_index(part.mesh.positions.size(), UINT32_MAX);
    live.mesh.indices.reserve(simple.indices.size());
    for (uint32_t v : simple.indices) {
      if (live_index[v] == UINT32_MAX) {
        live_index[v] = static_cast<uint32_t>(live.dense_vertex.size());
        live.dense_vertex.push_back(v);
      }
      live.mesh.indices.push_back(live_index[v]);
    }
    gather(part.mesh, live.dense_vertex, live.mesh, true);
    asset->triangles += part.mesh.indices.size() / 3;
    asset->live_triangles += live.mesh.indices.size() / 3;
    asset->live.push_back(std::move(live));
  }
  return asset;
}

}  // namespace

std::shared_ptr<const AvatarAsset> load_avatar(const std::string& dir, const std::string& ocio_config,
                                               const std::string& working_space, const std::string& weights) {
  const puppet::WeightMethod method = weight_method(weights);
  if (dir.empty())
    return make_asset("generic", generic_head(), generic_weights(method), kGenericTextureSpace, ocio_config,
                      working_space);
  if (!std::filesystem::is_directory(dir)) throw Error("avatar package '" + dir + "': no such folder");
  model::AvatarPackage pkg = model::load_package(dir);
  puppet::PuppetryWeights w = puppet::package_weights(pkg, method);
  return make_asset(dir, std::move(pkg.head), std::move(w), pkg.info.texture_colour_space, ocio_config,
                    working_space);
}

// One avatar on one GL context, touched only on its slot's render thread.
struct AvatarLayer::State {
  std::string ocio_config, working_space;
  FrameFormat frame;
  std::shared_ptr<const AvatarAsset> asset;
  std::unique_ptr<puppet::Deformer> deformer;  // poses the asset's head in place each tick
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<model::AvatarView> view;
  std::vector<render::Mesh> live;  // the asset's live meshes, posed each tick
  cv::Size target;
  int supersample = 0;
  render::Antialiasing method = render::Antialiasing::Silhouette;
  uint64_t draws = 0;                       // by `renderer`, the warm-up's included

  void use(std::shared_ptr<const AvatarAsset> next) {
    view.reset();
    asset = next ? std::move(next) : load_avatar("", ocio_config, working_space, "");
    deformer = std::make_unique<puppet::Deformer>(asset->head, asset->weights);
    // Only the skin's live vertices' normals are drawn (live[k] is head.parts[k]'s).
    for (size_t k = 0; k < asset->live.size(); ++k)
      if (asset->head.parts[k].part == model::Part::Skin) deformer->only_skin_normals(asset->live[k].dense_vertex);
    live.clear();
    for (const AvatarAsset::LivePart& part : asset->live) live.push_back(part.mesh);
  }

  // GL objects die on the thread whose context owns them.
  void release() {
    view.reset();
    renderer.reset();
    deformer.reset();
    asset.reset();
  }

  // The render target is the head's box; it changes only with the frame, the head size
  // or the antialiasing (a slot's TargetKey), so a slot makes one context.
  void ensure_target(cv::Size size, int ss) {
    if (renderer && size == target && ss == supersample && view) return;
    view.reset();
    if (!renderer || size != target || ss != supersample) {
      renderer.reset();
      draws = 0;
      // The colour once per pixel and the silhouette's coverage from ss x ss samples
      // (capped at the driver's maximum), a half target read back as half: on llvmpipe
      // a third of the cost of multisampling the whole draw (docs/performance.md).
      renderer = std::make_unique<render::Renderer>(size.width, size.height,
                                                    render::TargetOptions{ss, method, render::Precision::Half});
      target = size;
      supersample = ss;
    }
    view = std::make_unique<model::AvatarView>(*renderer, deformer->posed());
  }

  void draw(const anim::FapFrame& frame, const Settings& settings, glm::vec2 follow_offset_es, AvatarTile& tile) {
    if (!asset) use(nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    const HeadGeometry& g = asset->geometry;
    tile.asset = asset.get();
    Placement pl;
    pl.x = settings.head_x;
    pl.y = settings.head_y;
    pl.head_height = settings.head_height;
    pl.offset_es = follow_offset_es;
    const Framing framing = frame_head(g, pl, this->frame);
    ensure_target(framing.box.size(), static_cast<int>(settings.antialias));

    // The deformation poses the head (expression, jaw, lids, eyes and the head rotation
    // of FAPs 48-50 about the top of the spine, blended into the neck); the placement's
    // extra rotation turns the posed head about the same pivot.
    const model::Head& posed = deformer->deform(puppet::pose_from_frame(frame, deformer->fapu()));
    const glm::mat4 model = head_rotation(g, 0, 0, 0, glm::radians(settings.head_pitch_deg),
                                          glm::radians(settings.head_yaw_deg), glm::radians(settings.head_roll_deg));
    const StudioLight sl = studio_light(settings.key_intensity, settings.key_azimuth_deg, settings.key_elevation_deg,
                                        settings.fill_intensity, settings.ambient);
    render::Lighting light;
    light.key = {sl.key_direction, glm::vec3(sl.key_intensity)};
    light.fill = {sl.fill_direction, glm::vec3(sl.fill_intensity)};
    light.ambient = glm::vec3(sl.ambient);
    const auto t1 = std::chrono::steady_clock::now();
    tile.times.deform_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    // Only the rectangle the head covers this tick (inside the frame) is drawn, cleared
    // and read back: the box must hold any pose, the head fills a third of it.
    std::vector<const render::Mesh*> meshes;
    for (size_t k = 0; k < live.size(); ++k) {
      gather(posed.parts[k].mesh, asset->live[k].dense_vertex, live[k], false);
      meshes.push_back(&live[k]);
    }
    const cv::Rect covered = covered_rect(meshes, framing, model, this->frame, 2);
    tile.times.render_us = 0;
    if (covered.empty()) return;
    renderer->set_viewport(covered.width, covered.height);
    // The head is closed towards the camera: culling what faces away saves the
    // rasteriser a third of its work.
    // Lit at the vertices: the live mesh's triangles are a few pixels at the default
    // 1080p head, where that cannot be told from per-pixel lighting, and on llvmpipe it
    // takes about a fifth off the draw (docs/performance.md).
    std::vector<render::DrawItem> items = view->draw_items(model, render::Shading::LambertPerVertex);
    const render::Camera camera = crop(framing, covered).camera;
    // The silhouette's coverage needs no band of triangles from here: the renderer
    // counts the samples of the outline's pixels against the triangles that reach them.
    for (size_t k = 0; k < items.size(); ++k) {
      items[k].cull_back_faces = settings.cull_back_faces;
      items[k].blend = render::Blend::Opaque;  // skin, eyes and teeth are opaque
      if (k < live.size()) items[k].mesh = &live[k];
    }
    tile.context_draws_before = draws;
    tile.image = renderer->render_pixels(items, camera, glm::vec4(0.0f), light);
    // The data window need hold no more than the pixels with alpha, which the renderer
    // knows from the outline's mask without reading the tile again.
    tile.tight = renderer->last_drawn_rect();
    ++draws;
    tile.times.render_us = since_us(t1);
    const render::RenderTimes rt = renderer->last_times();
    tile.times.draw_us = rt.draw_us;
    tile.times.resolve_us = rt.resolve_us;
    tile.times.readback_us = rt.readback_us;
    tile.times.coverage_triangles = rt.coverage_triangles;
    tile.times.colour_pass_us = rt.colour_pass_us;
    tile.times.colour_readback_us = rt.colour_readback_us;
    tile.times.coverage_pass_us = rt.coverage_pass_us;
    tile.origin = covered.tl();
  }

  // One complete draw and readback of the rest pose, off screen, for `settings`'
  // target: the context's shaders are compiled (llvmpipe compiles a shader variant at
  // its first draw), the mesh and texture uploaded and every pass run once. Centred, so
  // a head placed off the frame is warmed up all the same (the box's size, and so the
  // context, does not depend on where it is placed).
  void warm_up(Settings settings) {
    settings.head_x = 0.5;
    settings.head_y = 0.5;
    AvatarTile tile;
    try {
      draw(anim::FapFrame{}, settings, glm::vec2(0.0f), tile);
    } catch (const std::exception& e) {
      throw Error("avatar '" + asset->name + "': the warm-up draw failed: " + e.what());
    }
    if (draws == 0) throw Error("avatar '" + asset->name + "': the warm-up draw covered no pixel");
  }
};

struct AvatarLayer::Slot {
  TargetKey key;
  std::shared_ptr<const AvatarAsset> asset;  // as asked for (nullptr = the generic head)
  std::unique_ptr<RenderThread> thread = std::make_unique<RenderThread>();
  std::unique_ptr<State> state = std::make_unique<State>();
  bool releasing = false;

  // Releases the GL objects on the slot's thread and joins it; never throws. A failed
  // warm-up not yet reported is rethrown by the first run() (and dropped: promote()
  // reports failures); the second releases what it left.
  ~Slot() {
    for (int attempt = 0; attempt < 2; ++attempt) {
      try {
        thread->run([s = state.get()] { s->release(); });
        break;
      } catch (...) {
      }
    }
    thread.reset();
  }
};

AvatarLayer::AvatarLayer(std::shared_ptr<const AvatarAsset> asset, std::string ocio_config, std::string working_space,
                         FrameFormat frame, const Settings& settings, WarmUpWait wait)
    : ocio_config_(std::move(ocio_config)),
      working_space_(std::move(working_space)),
      frame_(frame),
      wait_(wait),
      settings_(settings) {
  start_warm_up(std::move(asset), key_of(settings));
}

AvatarLayer::~AvatarLayer() = default;  // each Slot releases its GL objects on its thread

AvatarLayer::TargetKey AvatarLayer::key_of(const Settings& settings) const {
  return TargetKey{settings.head_height, settings.antialias, method_};
}

void AvatarLayer::start_warm_up(std::shared_ptr<const AvatarAsset> asset, const TargetKey& key) {
  // A warm-up that a newer request overtakes finishes beside and is then dropped.
  if (pending_) retired_.push_back(std::move(pending_));
  auto slot = std::make_unique<Slot>();
  slot->key = key;
  slot->asset = asset;
  State& s = *slot->state;
  s.ocio_config = ocio_config_;
  s.working_space = working_space_;
  s.frame = frame_;
  s.method = key.method;
  Settings settings = settings_;
  settings.head_height = key.head_height;
  settings.antialias = key.antialias;
  slot->thread->post([&s, asset = std::move(asset), settings]() mutable {
    s.use(std::move(asset));
    s.warm_up(settings);
  });
  pending_ = std::move(slot);
}

void AvatarLayer::promote(bool wait) {
  if (!pending_ || (!wait && pending_->thread->busy())) return;
  try {
    pending_->thread->run([] {});  // rethrows the warm-up's failure
  } catch (const std::exception& e) {
    warm_up_error_ = e.what();
    retired_.push_back(std::move(pending_));
    return;
  }
  ++warm_ups_;
  if (active_) retired_.push_back(std::move(active_));
  active_ = std::move(pending_);
}

void AvatarLayer::reap(bool wait) {
  // A retired slot's release is posted once it is idle and it is joined once that is
  // done, so the host's thread never waits for a context's teardown (unless `wait`).
  std::erase_if(retired_, [wait](std::unique_ptr<Slot>& slot) {
    if (!wait && slot->thread->busy()) return false;
    if (!slot->releasing) {
      slot->releasing = true;
      slot->thread->post([s = slot->state.get()] { s->release(); });
        if (!wait) return false;
    }
    return true;  // ~Slot: waits (nothing left when idle), then joins
  });
}

bool AvatarLayer::ready() {
  promote(false);
  return active_ != nullptr;
}

void AvatarLayer::set_antialiasing_method(render::Antialiasing method) {
  method_ = method;
  promote(true);  // whatever is warming finishes first
  start_warm_up(active_ ? active_->state->asset : nullptr, key_of(settings_));
  promote(true);
  reap(true);
}

void AvatarLayer::set_asset(std::shared_ptr<const AvatarAsset> asset) {
  start_warm_up(std::move(asset), key_of(settings_));
}

std::string AvatarLayer::take_warm_up_error() { return std::exchange(warm_up_error_, std::string()); }

AvatarTile AvatarLayer::render(const anim::FapFrame& frame, const Settings& settings, glm::vec2 follow_offset_es) {
  const bool wait = wait_ == WarmUpWait::Always;
  settings_ = settings;
  promote(wait);
  // A new target (head size, antialiasing) warms up on a context of its own while the
  // one on air goes on drawing at its own size. One warm-up at a time: a slider dragged
  // over many ticks warms up its latest value once the one before is done.
  if (!pending_ && active_ && !(active_->key == key_of(settings))) {
    start_warm_up(active_->state->asset, key_of(settings));
    promote(wait);
  }
  reap(wait);
  AvatarTile tile;
  if (!active_) return tile;
  Settings drawn = settings;
  drawn.head_height = active_->key.head_height;
  drawn.antialias = active_->key.antialias;
  active_->thread->run([&, s = active_->state.get()] { s->draw(frame, drawn, follow_offset_es, tile); });
  return tile;
}

}  // namespace faceover::plugin
