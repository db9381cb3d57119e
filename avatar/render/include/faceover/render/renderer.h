// faceover/render/renderer.h — headless OpenGL ES 3 renderer of textured triangle meshes.
//
// What it does: draws triangle meshes (positions, optional normals, texture coordinates
// and per-vertex RGBA) with an optional RGBA float texture, through one camera, into an
// offscreen float framebuffer, and returns the result as premultiplied, scene-linear
// RGBA floats. Nothing here knows about faces: the avatar modeller uses it to bake
// textures (a mesh whose positions are texture coordinates) and to make previews; the
// plugin's puppetry will use it to draw the animated avatar layer.
//
// Context: EGL on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless, no X,
// no GPU needed: llvmpipe), falling back to the default EGL display with a pbuffer.
// If no EGL display can be opened the constructor throws faceover::Error saying so.
//
// Conventions:
//   - Images are faceover::ImageRGBA (support/image.h): rows top first, RGB
//     premultiplied by A, linear (whatever linear space the caller works in; the
//     renderer never converts colour: textures are converted to the working space
//     with faceover::colour before upload).
//   - Antialiasing, n samples per axis (n x n per pixel), either way coverage-weighted
//     silhouettes and alpha:
//       Antialiasing::Supersample renders at n times the size and box-filters down on
//       the CPU (cv::INTER_AREA): every sample shaded, exact, n^2 times the work; what
//       the texture bakes and previews use.
//       Antialiasing::Multisample draws into a GL multisample renderbuffer of n^2
//       samples (capped at the driver's GL_MAX_SAMPLES: 4 on llvmpipe) resolved with
//       glBlitFramebuffer: coverage and depth per sample, shading once per pixel, no
//       CPU filter.
//       Antialiasing::Silhouette draws the colour single-sampled at 1x and reads it
//       back; its outline (drawn pixels beside undrawn ones and the reverse) is the only
//       place coverage is needed. By default the renderer counts each outline pixel's
//       n x n samples on the CPU against the triangles whose screen box reaches it
//       (TargetOptions::coverage_on_cpu: no multisample target to clear, draw, resolve
//       and read back); otherwise (and for `deformed` items, or triangles GL would
//       clip) it draws those triangles again (same culling, no depth, no shading) into
//       an 8-bit multisample target of n^2 samples (capped as above) whose resolve is
//       the coverage, narrowed to the triangles whose screen box touches the outline
//       (TargetOptions::coverage_at_outline_only). The outline's pixels are scaled by
//       their coverage, and those whose centre missed every triangle take the mean
//       colour of the 4-neighbours that were hit. DrawItem::coverage_indices narrows
//       the triangles counted to a band along the outline. Edges inside the silhouette
//       (the lips', lids' and nose's, an ear over the cheek) stay single-sampled. What
//       the live layer uses: on llvmpipe a fraction of Multisample's cost
//       (docs/performance.md).
//   - Precision: Float32 renders into RGBA32F; Half into RGBA16F and reads it back as
//     half floats directly when the driver's GL_IMPLEMENTATION_COLOR_READ_TYPE allows
//     (llvmpipe does), else as floats converted on the CPU.
//   - Texture coordinates: (0,0) is the bottom-left corner of a texture image, (1,1)
//     the top-right (OpenGL convention); the renderer flips rows on upload.
//   - Camera: OpenGL clip space, right-handed eye space looking down -z.
//   - Blending of a DrawItem is premultiplied "over" (ONE, ONE_MINUS_SRC_ALPHA) or
//     additive (ONE, ONE); the colour written is vertex colour x texture x shading.
//
// Threading: a Renderer owns one EGL context; use it from one thread at a time
// (render() makes the context current on the calling thread). Several Renderers may
// exist in one process.
// Errors: faceover::Error for EGL/GL failures and for malformed meshes (naming the
// mesh field at fault).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "faceover/support/image.h"

namespace faceover::render {

class DeformedMesh;
struct DeformState;

/// The glm view of one pixel of a faceover::ImageRGBA.
inline glm::vec4 to_vec4(PixelRGBA p) { return {p.r, p.g, p.b, p.a}; }
inline PixelRGBA to_pixel(glm::vec4 v) { return {v.r, v.g, v.b, v.a}; }

/// A triangle mesh. Optional attributes are either empty or one per position.
struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;   ///< needed for Shading::Lambert and LambertPerVertex
  std::vector<glm::vec2> uvs;       ///< needed when a texture is bound
  std::vector<glm::vec4> colours;   ///< premultiplied RGBA multiplier; empty = opaque white
  std::vector<uint32_t> indices;    ///< three per triangle

  /// Throws faceover::Error naming `name` and the field at fault when attribute
  /// counts disagree or an index is out of range.
  void validate(const std::string& name) const;
};

enum class Shading : uint32_t {
  Unlit = 1,    ///< colour = vertex colour x texture
  Lambert = 2,  ///< also x the Lighting (key, fill, ambient), two-sided, per pixel
  /// The same Lighting evaluated at the vertices and interpolated (Gouraud), two-sided
  /// (one-sided where the item culls back faces: they are never drawn). For meshes whose
  /// triangles cover a few pixels, where it differs from Lambert by a small fraction of
  /// the albedo (a highlight smaller than a triangle is flattened); on llvmpipe it
  /// takes about a fifth off the draw. What the live avatar layer uses. Items posed on
  /// the GPU (`deformed`) are lit per pixel, as Lambert.
  LambertPerVertex = 3,
};

enum class Blend : uint32_t {
  Over = 1,      ///< premultiplied over what is already drawn
  Additive = 2,  ///< added to what is already drawn (for weighted texture bakes)
  Opaque = 3,    ///< replaces what is drawn (no blending: the rasteriser never reads the
                 ///< target); the same as Over for a surface whose alpha is 1
};

/// View and projection matrices (OpenGL conventions).
struct Camera {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};

  /// An orthographic camera looking from `eye` at `target`, showing a window of
  /// `width` x `height` world units centred on the target.
  static Camera orthographic(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float width,
                             float height, float near_dist, float far_dist);
  /// A perspective camera; `fov_y_rad` is the full vertical field of view.
  static Camera perspective(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fov_y_rad,
                            float aspect, float near_dist, float far_dist);
  /// Maps the world rectangle [x0,x1] x [y0,y1] of the z = 0 plane straight onto the
  /// image (x right, y up), depth from z in [-1, 1]: used to render into texture space.
  static Camera plane(float x0, float x1, float y0, float y1);
};

/// A directional light: where it comes from (world space, need not be unit) and its
/// colour x intensity in linear light (the working space's RGB; 1 = a white light
/// that makes a surface facing it show its albedo).
struct DirectionalLight {
  glm::vec3 direction_to_light{0.0f, 0.0f, 1.0f};
  glm::vec3 colour{1.0f};
};

/// The lights of Shading::Lambert, in linear light: a surface of albedo c with normal n
/// shows c x (ambient + key.colour max(0, n.key) + fill.colour max(0, n.fill)), lit
/// two-sided. The defaults are a studio three-quarter set-up for a head facing +z seen
/// by a camera on +z: key from the camera's left and above, fill from the right at a
/// third of the key, a little ambient so the shadow side never goes black; a face
/// square to the camera comes out at about its albedo.
struct Lighting {
  DirectionalLight key{{-0.50f, 0.45f, 0.74f}, glm::vec3(0.80f)};
  DirectionalLight fill{{0.65f, 0.05f, 0.76f}, glm::vec3(0.27f)};
  glm::vec3 ambient{0.15f};

  /// One light plus ambient, shading = ambient + (1 - ambient) max(0, n.l): what the
  /// texture bakes and the previews use.
  static Lighting single(glm::vec3 direction_to_light, float ambient);
  /// Throws faceover::Error naming the field when a colour is negative or not finite
  /// or a direction is zero.
  void validate() const;
};

enum class Antialiasing : uint32_t {
  Supersample = 1,  ///< render n times larger, box-filter down on the CPU
  Multisample = 2,  ///< GL multisample renderbuffer, resolved by glBlitFramebuffer
  Silhouette = 3,   ///< colour once per pixel; n x n-sample coverage of the silhouette only
};

enum class Precision : uint32_t {
  Float32 = 1,  ///< RGBA32F target, float readback (texture bakes accumulate in it)
  Half = 2,     ///< RGBA16F target, half readback, half textures (the live layer)
};

/// How a Renderer's target is made.
struct TargetOptions {
  int antialias = 1;  ///< samples per axis, 1..4 (1 = none)
  Antialiasing method = Antialiasing::Supersample;
  Precision precision = Precision::Float32;
  /// Antialiasing::Silhouette only: the coverage pass draws only the triangles whose
  /// screen bounding box touches a 2-pixel cell holding an outline pixel of the
  /// single-sampled colour (drawn with an undrawn 4-neighbour or undrawn with a drawn
  /// one). Same pixels, fewer triangles; false draws every coverage triangle (the
  /// reference the tests and benches compare against). Items drawn with `deformed`
  /// (posed on the GPU, positions unknown here) are never narrowed.
  bool coverage_at_outline_only = true;
  /// Antialiasing::Silhouette only: the coverage of each outline pixel is counted on
  /// the CPU, its n x n samples (n = antialias; for 2 the standard 4x multisample
  /// pattern, otherwise an n-rooks grid, never capped at GL_MAX_SAMPLES) tested against
  /// the coverage triangles whose screen box touches the outline, culled as GL culls
  /// them: no multisample target to clear, draw, resolve and read back (on llvmpipe
  /// that was a third of the tick, docs/performance.md). The GL multisample pass is
  /// used instead when this is false, when an item is `deformed` (its positions are
  /// posed on the GPU) or when a coverage triangle reaches past the near or far plane or
  /// behind the eye (GL clips it); RenderTimes::coverage_by_gl says which ran.
  bool coverage_on_cpu = true;
};

/// Where the last render() spent its time, microseconds of wall time on the calling
/// thread (the GL work is finished inside each stage: glFinish after the draw).
struct RenderTimes {
  double draw_us = 0;      ///< clear, uploads, draw calls, until the rasteriser is done
  double resolve_us = 0;   ///< the multisample resolve (glBlitFramebuffer); 0 otherwise
  double readback_us = 0;  ///< glReadPixels, the outline's blend, the supersample filter
                           ///< (Silhouette: the colour's readback is in draw_us, it
                           ///< comes before the coverage pass)
  size_t coverage_triangles = 0;  ///< Silhouette: triangles the coverage counted (CPU) or
                                  ///< drew (GL)
  // Silhouette: draw_us in its three parts.
  double colour_pass_us = 0;      ///< clear, uploads and the colour's draws, rasterised
  double colour_readback_us = 0;  ///< the colour's glReadPixels and its outline mask
  double coverage_pass_us = 0;    ///< the coverage: counted on the CPU, or narrowing and
                                  ///< the GL draws, rasterised
  bool coverage_by_gl = false;    ///< Silhouette: the GL multisample pass made the coverage
};

/// One mesh to draw. The mesh (and the texture id) must stay valid during render().
struct DrawItem {
  const Mesh* mesh = nullptr;
  uint32_t texture_id = 0;  ///< from Renderer::add_texture; 0 = untextured
  glm::mat4 model{1.0f};
  Shading shading = Shading::Lambert;
  Blend blend = Blend::Over;
  bool depth_test = true;
  bool cull_back_faces = false;
  /// When set, the triangles drawn instead of mesh->indices (into the same vertices):
  /// a simplified mesh (render/simplify.h) drawn from the dense mesh's positions and
  /// normals. Must stay valid during render().
  const std::vector<uint32_t>* indices = nullptr;
  /// Antialiasing::Silhouette only: when set, the triangles its coverage pass draws
  /// instead of all of them: a band along the outline (render/silhouette.h), enough
  /// for every pixel within about a pixel of it. Must stay valid during render().
  const std::vector<uint32_t>* coverage_indices = nullptr;
  /// When set, the vertices are posed in the vertex shader (render/face_deform.h) from
  /// its buffers, uploaded once, and `deform_state`; `mesh` is then the neutral mesh it
  /// was made from (checked, never uploaded). Both must stay valid during render().
  const DeformedMesh* deformed = nullptr;
  const DeformState* deform_state = nullptr;
};

class Renderer {
 public:
  /// Opens an EGL display and a GLES 3 context with a `width_px` x `height_px` float
  /// target. `supersample` (1..4) renders at that multiple and box-filters down.
  Renderer(int width_px, int height_px, int supersample = 1);
  /// The same with the antialiasing method and precision chosen (see TargetOptions).
  Renderer(int width_px, int height_px, const TargetOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  [[nodiscard]] int width_px() const;
  [[nodiscard]] int height_px() const;
  /// Makes this renderer's context current on the calling thread: for objects that own
  /// GL resources in it (render/face_deform.h).
  void make_current() const;
  /// The GL_RENDERER string (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  [[nodiscard]] std::string gl_renderer() const;

  /// Uploads an RGBA float image as a linearly filtered, edge-clamped texture, stored at
  /// the target's precision (RGBA32F, or RGBA16F for Precision::Half: values past the
  /// half range, 65504, become infinite).
  uint32_t add_texture(const ImageRGBA& image);
  /// Replaces the pixels of texture `id` (any size).
  void update_texture(uint32_t id, const ImageRGBA& image);
  void remove_texture(uint32_t id);

  /// Limits later render() calls to a `width_px` x `height_px` image (at most the
  /// size given at construction; the camera maps onto it): a caller whose subject's
  /// size changes every frame (the plugin's avatar box) draws, clears and reads back
  /// only what it needs without a new context. Throws faceover::Error when too large.
  void set_viewport(int width_px, int height_px);

  /// Draws `items` in order through `camera` over a target cleared to `clear`
  /// (premultiplied) and returns the pixels.
  ImageRGBA render(const std::vector<DrawItem>& items, const Camera& camera,
                   glm::vec4 clear = glm::vec4(0.0f), const Lighting& lighting = Lighting{});
  /// The same, returning the pixels as they were read back, rows top first: CV_16FC4
  /// for Precision::Half (no float conversion anywhere), CV_32FC4 for Float32. The
  /// matrix is valid until the next render call: it is a view into the readback
  /// buffer that every render reuses.
  cv::Mat render_pixels(const std::vector<DrawItem>& items, const Camera& camera,
                        glm::vec4 clear = glm::vec4(0.0f), const Lighting& lighting = Lighting{});
  /// The stages of the last render.
  [[nodiscard]] RenderTimes last_times() const;
  /// The bounding box of the last render's pixels with alpha > 0 (image coordinates;
  /// empty if none), known from the outline's mask where the silhouette is antialiased
  /// (no second pass over the image), found from the image when asked otherwise: what a
  /// caller's data window must hold.
  [[nodiscard]] cv::Rect last_drawn_rect() const;
  /// The multisample count in use (1 without multisampling).
  [[nodiscard]] int samples() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace faceover::render
