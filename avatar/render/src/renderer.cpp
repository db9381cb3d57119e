// Drawing meshes into the float target and reading it back; the EGL/GL set-up is in
// gl_context.cpp. See the header for conventions.
#include "faceover/render/renderer.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <opencv2/imgproc.hpp>

#include "faceover/render/outline.h"
#include "faceover/support/error.h"
#include "face_deform_draw.h"
#include "gl_context.h"

namespace faceover::render {

void Mesh::validate(const std::string& name) const {
  const size_t n = positions.size();
  if (n == 0) throw Error("mesh '" + name + "': no positions");
  if (!normals.empty() && normals.size() != n)
    throw Error("mesh '" + name + "': " + std::to_string(normals.size()) + " normals for " + std::to_string(n) + " positions");
  if (!uvs.empty() && uvs.size() != n)
    throw Error("mesh '" + name + "': " + std::to_string(uvs.size()) + " uvs for " + std::to_string(n) + " positions");
  if (!colours.empty() && colours.size() != n)
    throw Error("mesh '" + name + "': " + std::to_string(colours.size()) + " colours for " + std::to_string(n) + " positions");
  if (indices.size() % 3 != 0) throw Error("mesh '" + name + "': index count " + std::to_string(indices.size()) + " is not a multiple of 3");
  for (size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= n)
      throw Error("mesh '" + name + "': index " + std::to_string(i) + " = " + std::to_string(indices[i]) + " is out of range (" + std::to_string(n) + " positions)");
}

Camera Camera::orthographic(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float width, float height,
                            float near_dist, float far_dist) {
  Camera c;
  c.view = glm::lookAt(eye, target, up);
  c.projection = glm::ortho(-width / 2, width / 2, -height / 2, height / 2, near_dist, far_dist);
  return c;
}

Camera Camera::perspective(glm::vec3 eye, glm::vec3 target, glm::vec3 up, float fov_y_rad, float aspect,
                           float near_dist, float far_dist) {
  Camera c;
  c.view = glm::lookAt(eye, target, up);
  c.projection = glm::perspective(fov_y_rad, aspect, near_dist, far_dist);
  return c;
}

Camera Camera::plane(float x0, float x1, float y0, float y1) {
  Camera c;
  c.view = glm::mat4(1.0f);
  c.projection = glm::ortho(x0, x1, y0, y1, -1.0f, 1.0f);
  return c;
}

Lighting Lighting::single(glm::vec3 direction_to_light, float ambient) {
  Lighting l;
  l.key = {direction_to_light, glm::vec3(1.0f - ambient)};
  l.fill = {glm::vec3(0, 0, 1), glm::vec3(0.0f)};
  l.ambient = glm::vec3(ambient);
  return l;
}

void Lighting::validate() const {
  auto check_colour = [](const glm::vec3& c, const char* field) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(c[k]) || c[k] < 0)
        throw Error(std::string("render: lighting ") + field + " must be finite and >= 0 in each channel");
  };
  auto check_direction = [](const glm::vec3& d, const char* field) {
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) || glm::length(d) < 1e-6f)
      throw Error(std::string("render: lighting ") + field + " must be a finite, non-zero direction");
  };
  check_colour(key.colour, "key.colour");
  check_colour(fill.colour, "fill.colour");
  check_colour(ambient, "ambient");
  check_direction(key.direction_to_light, "key.direction_to_light");
  check_direction(fill.direction_to_light, "fill.direction_to_light");
}

namespace {

// The surface's attributes and transforms, the start of both surface vertex shaders
// (after the #version line and any #define).
const char* kSurfaceInputs = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_col;
uniform mat4 u_mvp;
uniform mat3 u_normal_matrix;
)";

const char* kVertexShader = R"(
out vec3 v_nrm;
out vec2 v_uv;
out vec4 v_col;
void main() {
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  v_nrm = u_normal_matrix * a_nrm;
  v_uv = a_uv;
  v_col = a_col;
}
)";

}  // namespace

// Shared with the vertex-shader deformation (face_deform.cpp): the same shading.
const char* const kFragmentShader = R"(#version 300 es
precision highp float;
in vec3 v_nrm;
in vec2 v_uv;
in vec4 v_col;
uniform sampler2D u_tex;
uniform int u_has_tex;
uniform int u_lit;
uniform vec3 u_key_dir;
uniform vec3 u_key_colour;
uniform vec3 u_fill_dir;
uniform vec3 u_fill_colour;
uniform vec3 u_ambient;
out vec4 o_colour;
void main() {
  vec4 c = v_col;
  if (u_has_tex == 1) c *= texture(u_tex, v_uv);
  if (u_lit == 1) {
    vec3 n = normalize(v_nrm);
    if (!gl_FrontFacing) n = -n;
    c.rgb *= u_ambient + u_key_colour * max(dot(n, u_key_dir), 0.0) + u_fill_colour * max(dot(n, u_fill_dir), 0.0);
  }
  o_colour = c;
}
)";

namespace {

// Shading::LambertPerVertex: the same lights at the vertices, interpolated (Gouraud).
// The fragment shader then interpolates 6 or 9 values instead of 9 and does no
// normalize and no dot products: on llvmpipe, where the shader runs per 4x4 block for
// every block a triangle touches, about a fifth of the colour pass (docs/performance.md).
// TWO_SIDED (items drawn without culling) also passes the back side's lighting.
const char* kPerVertexVertexShader = R"(
uniform vec3 u_key_dir;
uniform vec3 u_key_colour;
uniform vec3 u_fill_dir;
uniform vec3 u_fill_colour;
uniform vec3 u_ambient;
out vec2 v_uv;
out vec4 v_col;
#ifdef TWO_SIDED
out vec3 v_back;
#endif
vec3 light(vec3 n) {
  return u_ambient + u_key_colour * max(dot(n, u_key_dir), 0.0) + u_fill_colour * max(dot(n, u_fill_dir), 0.0);
}
void main() {
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  vec3 n = normalize(u_normal_matrix * a_nrm);
  v_uv = a_uv;
  v_col = vec4(a_col.rgb * light(n), a_col.a);
#ifdef TWO_SIDED
  v_back = a_col.rgb * light(-n);
#endif
}
)";

const char* kPerVertexFragmentShader = R"(
precision highp float;
in vec2 v_uv;
in vec4 v_col;
#ifdef TWO_SIDED
in vec3 v_back;
#endif
uniform sampler2D u_tex;
uniform int u_has_tex;
out vec4 o_colour;
void main() {
  vec4 c = v_col;
#ifdef TWO_SIDED
  if (!gl_FrontFacing) c.rgb = v_back;
#endif
  if (u_has_tex == 1) c *= texture(u_tex, v_uv);
  o_colour = c;
}
)";

// The silhouette pass: where any drawn triangle covers a sample, nothing else.
const char* kCoverageVertexShader = R"(#version 300 es
layout(location = 0) in vec3 a_pos;
uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }
)";

}  // namespace

const char* const kCoverageFragmentShader = R"(#version 300 es
precision mediump float;
out vec4 o_colour;
void main() { o_colour = vec4(1.0); }
)";

namespace {

}  // namespace

struct Renderer::Impl {
  int width = 0, height = 0;
  TargetOptions options;
  int samples = 1;             // multisample count of ms_fbo (1 = no multisampling)
  int view_w = 0, view_h = 0;  // set_viewport; the full size by default
  GlContext context;
  // fbo is what is read back (single-sampled; supersample x the size for Supersample);
  // ms_fbo, when multisampling, is what is drawn into and resolved into fbo.
  GLuint fbo = 0, colour_rb = 0, depth_rb = 0;
  GLuint ms_fbo = 0, ms_colour_rb = 0, ms_depth_rb = 0;
  // Antialiasing::Silhouette: the coverage pass draws into cov_ms_fbo (8-bit, `samples`
  // samples, no depth) resolved into cov_fbo and read back as cov_readback.
  GLuint cov_ms_fbo = 0, cov_ms_rb = 0, cov_fbo = 0, cov_rb = 0;
  GLuint cov_program = 0;
  GLint cov_u_mvp = -1;
  GLenum cov_read_format = GL_RGBA;
  std::vector<uint8_t> cov_readback;
  std::vector<uint16_t> sample_bits;  // the CPU coverage's samples, per pixel
  // A surface program and its uniforms (-1 where it has none: GL ignores those).
  struct Surface {
    GLuint id = 0;
    GLint u_mvp = -1, u_nmat = -1, u_tex = -1, u_has_tex = -1, u_lit = -1;
    GLint u_key_dir = -1, u_key_colour = -1, u_fill_dir = -1, u_fill_colour = -1, u_ambient = -1;
    void link(const char* vertex, const char* fragment) {
      id = link_program(vertex, fragment);
      u_mvp = glGetUniformLocation(id, "u_mvp");
      u_nmat = glGetUniformLocation(id, "u_normal_matrix");
      u_tex = glGetUniformLocation(id, "u_tex");
      u_has_tex = glGetUniformLocation(id, "u_has_tex");
      u_lit = glGetUniformLocation(id, "u_lit");
      u_key_dir = glGetUniformLocation(id, "u_key_dir");
      u_key_colour = glGetUniformLocation(id, "u_key_colour");
      u_fill_dir = glGetUniformLocation(id, "u_fill_dir");
      u_fill_colour = glGetUniformLocation(id, "u_fill_colour");
      u_ambient = glGetUniformLocation(id, "u_ambient");
    }
  };
  Surface per_pixel;                 // Unlit and Lambert
  Surface per_vertex[2];             // LambertPerVertex: [0] culled (front only), [1] two-sided
  GLuint vao = 0;
  GLuint vbo[4] = {0, 0, 0, 0};
  GLuint ibo = 0;
  GLenum read_type = GL_FLOAT;  // what glReadPixels reads fbo as
  std::map<uint32_t, GLuint> textures;
  uint32_t next_texture = 1;
  // The readback: one row of the whole target's pixels, made once; each render's image
  // (rows top first: drawn upside down) is a w x h view of its start. A cv::Mat, so an
  // image a caller still holds keeps its memory when this renderer is gone (the plugin
  // retires a context while the tile it drew is still being written).
  cv::Mat readback;
  cv::Mat pixels;                 // rows top first: what render_pixels returns
  cv::Mat converted;              // the supersampled or converted image, where it is not the readback
  cv::Rect drawn_rect;            // last_drawn_rect(), Silhouette (known from the outline)
  RenderTimes times;

  [[nodiscard]] bool msaa() const { return samples > 1 && options.method == Antialiasing::Multisample; }
  [[nodiscard]] bool silhouette() const { return samples > 1 && options.method == Antialiasing::Silhouette; }
  [[nodiscard]] int scale() const { return options.method == Antialiasing::Supersample ? options.antialias : 1; }

  static GLuint attach(GLenum attachment, GLenum format, int samples, int w, int h) {
    GLuint rb = 0;
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    if (samples > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, w, h);
    else glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
    return rb;
  }

  void create_targets() {
    const char* ext = reinterpret_cast<const char*>(glGetString(GL_EXTENSIONS));
    if (!ext || !std::strstr(ext, "GL_EXT_color_buffer_float"))
      throw Error("render: GL_EXT_color_buffer_float is missing (float render targets are required)");
    const GLenum colour_format = options.precision == Precision::Half ? GL_RGBA16F : GL_RGBA32F;
    const int w = width * scale(), h = height * scale();
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    colour_rb = attach(GL_COLOR_ATTACHMENT0, colour_format, 1, w, h);
    if (options.method != Antialiasing::Supersample && options.antialias > 1) {
      GLint max_samples = 1;
      glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
      samples = std::max(1, std::min(options.antialias * options.antialias, static_cast<int>(max_samples)));
    }
    if (samples > 1 && options.method == Antialiasing::Multisample) {
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("render: the float resolve framebuffer is incomplete");
      glGenFramebuffers(1, &ms_fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
      ms_colour_rb = attach(GL_COLOR_ATTACHMENT0, colour_format, samples, w, h);
      ms_depth_rb = attach(GL_DEPTH_ATTACHMENT, GL_DEPTH_COMPONENT24, samples, w, h);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("render: the " + std::to_string(samples) + "x multisample float framebuffer is incomplete");
    } else {
      depth_rb = attach(GL_DEPTH_ATTACHMENT, GL_DEPTH_COMPONENT24, 1, w, h);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("render: the float framebuffer is incomplete");
    }
    if (samples > 1 && options.method == Antialiasing::Silhouette) {
      // 8-bit coverage: 4 samples resolve to 0, 64, 128, 191, 255; one byte a sample.
      glGenFramebuffers(1, &cov_fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, cov_fbo);
      cov_rb = attach(GL_COLOR_ATTACHMENT0, GL_R8, 1, w, h);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("render: the coverage resolve framebuffer is incomplete");
      GLint read_format = 0, type = 0;
      glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_FORMAT, &read_format);
      glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_TYPE, &type);
      cov_read_format = read_format == GL_RED && type == GL_UNSIGNED_BYTE ? GL_RED : GL_RGBA;
      glGenFramebuffers(1, &cov_ms_fbo);
      glBindFramebuffer(GL_FRAMEBUFFER, cov_ms_fbo);
      cov_ms_rb = attach(GL_COLOR_ATTACHMENT0, GL_R8, samples, w, h);
      if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("render: the " + std::to_string(samples) + "x multisample coverage framebuffer is incomplete");
      cov_program = link_program(kCoverageVertexShader, kCoverageFragmentShader);
      cov_u_mvp = glGetUniformLocation(cov_program, "u_mvp");
    }
    // A half target is read back as half when the driver offers that pair (besides
    // RGBA/FLOAT, which every float target allows): half the bytes, no conversion.
    if (options.precision == Precision::Half) {
      glBindFramebuffer(GL_FRAMEBUFFER, fbo);
      GLint read_format = 0, type = 0;
      glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_FORMAT, &read_format);
      glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_TYPE, &type);
      read_type = read_format == GL_RGBA && type == GL_HALF_FLOAT ? GL_HALF_FLOAT : GL_FLOAT;
    }
    check_gl("creating the render targets");

    per_pixel.link((std::string("#version 300 es") + kSurfaceInputs + kVertexShader).c_str(), kFragmentShader);
    for (int two_sided = 0; two_sided < 2; ++two_sided) {
      const std::string head = std::string("#version 300 es\n") + (two_sided ? "#define TWO_SIDED\n" : "");
      per_vertex[two_sided].link((head + kSurfaceInputs + kPerVertexVertexShader).c_str(),
                                 (head + kPerVertexFragmentShader).c_str());
    }
    glGenVertexArrays(1, &vao);
    glGenBuffers(4, vbo);
    glGenBuffers(1, &ibo);
  }
};

Renderer::Renderer(int width_px, int height_px, int supersample)
    : Renderer(width_px, height_px, TargetOptions{supersample, Antialiasing::Supersample, Precision::Float32}) {}

Renderer::Renderer(int width_px, int height_px, const TargetOptions& options) : impl_(std::make_unique<Impl>()) {
  if (width_px <= 0 || height_px <= 0 || width_px > 8192 || height_px > 8192)
    throw Error("render: image size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                " is out of range (1..8192)");
  if (options.antialias < 1 || options.antialias > 4) throw Error("render: antialias (supersample) must be 1..4");
  if (options.method != Antialiasing::Supersample && options.method != Antialiasing::Multisample &&
      options.method != Antialiasing::Silhouette)
    throw Error("render: unknown antialiasing method");
  if (options.precision != Precision::Float32 && options.precision != Precision::Half)
    throw Error("render: unknown precision");
  impl_->width = impl_->view_w = width_px;
  impl_->height = impl_->view_h = height_px;
  impl_->options = options;
  impl_->create_targets();
}

Renderer::~Renderer() {
  if (!impl_ || !impl_->context.try_make_current()) return;
  for (auto& [id, tex] : impl_->textures) glDeleteTextures(1, &tex);
  glDeleteBuffers(4, impl_->vbo);
  glDeleteBuffers(1, &impl_->ibo);
  glDeleteVertexArrays(1, &impl_->vao);
  glDeleteProgram(impl_->per_pixel.id);
  for (const auto& p : impl_->per_vertex) glDeleteProgram(p.id);
  if (impl_->cov_program) glDeleteProgram(impl_->cov_program);
  for (GLuint rb : {impl_->colour_rb, impl_->depth_rb, impl_->ms_colour_rb, impl_->ms_depth_rb, impl_->cov_ms_rb,
                    impl_->cov_rb})
    if (rb) glDeleteRenderbuffers(1, &rb);
  for (GLuint fb : {impl_->fbo, impl_->ms_fbo, impl_->cov_ms_fbo, impl_->cov_fbo})
    if (fb) glDeleteFramebuffers(1, &fb);
}

void Renderer::set_viewport(int width_px, int height_px) {
  if (width_px < 1 || height_px < 1 || width_px > impl_->width || height_px > impl_->height)
    throw Error("render: viewport " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                " does not fit the " + std::to_string(impl_->width) + "x" + std::to_string(impl_->height) + " target");
  impl_->view_w = width_px;
  impl_->view_h = height_px;
}

int Renderer::width_px() const { return impl_->width; }
cv::Rect Renderer::last_drawn_rect() const {
  // Only the silhouette's outline knows it for free; the other methods find it when asked.
  if (impl_->silhouette()) return impl_->drawn_rect;
  return impl_->pixels.empty() ? cv::Rect() : cv::boundingRect(drawn_mask(impl_->pixels));
}

RenderTimes Renderer::last_times() const { return impl_->times; }
int Renderer::samples() const { return impl_->samples; }
int Renderer::height_px() const { return impl_->height; }

void Renderer::make_current() const { impl_->context.make_current(); }

std::string Renderer::gl_renderer() const {
  impl_->context.make_current();
  return reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

namespace {
// A Half target samples a half texture: the albedo keeps 11 significant bits, more than
// the half target it is written into, and llvmpipe's sampler reads half the bytes (at
// the live head's ~1.1-1.7 texels per pixel the float texture's 16 MB is what the colour
// pass waits on; docs/performance.md).
void upload(GLuint tex, const ImageRGBA& image, Precision precision) {
  if (image.empty() || image.pixels.size() != static_cast<size_t>(image.width_px) * image.height_px * 4)
    throw Error("render: texture image is empty or its pixel count does not match its size");
  // Rows top first in Image; GL wants the bottom row first so uv (0,0) is bottom-left.
  const cv::Mat rows(image.height_px, image.width_px, CV_32FC4, const_cast<float*>(image.pixels.data()));
  cv::Mat flipped;
  cv::flip(rows, flipped, 0);
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (precision == Precision::Half) {
    cv::Mat half;
    flipped.convertTo(half, CV_16F);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16F, image.width_px, image.height_px, 0, GL_RGBA, GL_HALF_FLOAT, half.data);
  } else {
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, image.width_px, image.height_px, 0, GL_RGBA, GL_FLOAT, flipped.data);
  }
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}
}  // namespace

uint32_t Renderer::add_texture(const ImageRGBA& image) {
  impl_->context.make_current();
  GLuint tex = 0;
  glGenTextures(1, &tex);
  upload(tex, image, impl_->options.precision);
  const uint32_t id = impl_->next_texture++;
  impl_->textures[id] = tex;
  return id;
}

void Renderer::update_texture(uint32_t id, const ImageRGBA& image) {
  impl_->context.make_current();
  auto it = impl_->textures.find(id);
  if (it == impl_->textures.end()) throw Error("render: unknown texture id " + std::to_string(id));
  upload(it->second, image, impl_->options.precision);
}

void Renderer::remove_texture(uint32_t id) {
  impl_->context.make_current();
  auto it = impl_->textures.find(id);
  if (it == impl_->textures.end()) return;
  glDeleteTextures(1, &it->second);
  impl_->textures.erase(it);
}

ImageRGBA Renderer::render(const std::vector<DrawItem>& items, const Camera& camera, glm::vec4 clear,
                           const Lighting& lighting) {
  const cv::Mat pixels = render_pixels(items, camera, clear, lighting);
  ImageRGBA result(pixels.cols, pixels.rows);
  cv::Mat out(pixels.rows, pixels.cols, CV_32FC4, result.pixels.data());
  pixels.convertTo(out, CV_32F);
  return result;
}

namespace {

// The triangles item k draws, and those its silhouette coverage counts (checked).
const std::vector<uint32_t>& drawn_triangles_of(const std::vector<DrawItem>& items, size_t k) {
  return items[k].indices ? *items[k].indices : items[k].mesh->indices;
}
const std::vector<uint32_t>& coverage_triangles_of(const std::vector<DrawItem>& items, size_t k) {
  const DrawItem& it = items[k];
  if (!it.coverage_indices) return drawn_triangles_of(items, k);
  const std::vector<uint32_t>& given = *it.coverage_indices;
  if (given.size() % 3 != 0) throw Error("render: draw item " + std::to_string(k) + ": coverage index count is not a multiple of 3");
  for (uint32_t i : given)
    if (i >= it.mesh->positions.size()) throw Error("render: draw item " + std::to_string(k) + ": coverage index out of range");
  return given;
}

}  // namespace

cv::Mat Renderer::render_pixels(const std::vector<DrawItem>& items, const Camera& camera, glm::vec4 clear,
                                const Lighting& lighting) {
  using Clock = std::chrono::steady_clock;
  const auto us = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::micro>(b - a).count();
  };
  Impl& d = *impl_;
  d.context.make_current();
  const auto t0 = Clock::now();
  // Drawn upside down, so GL's rows (bottom first in memory) are the image's rows top
  // first and the readback is the image as it is: no flip, no copy. The flip reverses
  // every triangle's winding on screen, so the front is clockwise (culling,
  // gl_FrontFacing and the CPU coverage all agree).
  const glm::mat4 upside_down = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, -1.0f, 1.0f));
  const auto mvp_of = [&](const DrawItem& it) { return upside_down * camera.projection * camera.view * it.model; };
  glFrontFace(GL_CW);
  const int w = d.view_w * d.scale(), h = d.view_h * d.scale();
  glBindFramebuffer(GL_FRAMEBUFFER, d.msaa() ? d.ms_fbo : d.fbo);
  glViewport(0, 0, w, h);
  glScissor(0, 0, w, h);  // the clear too stays inside the viewport
  glEnable(GL_SCISSOR_TEST);
  glDepthMask(GL_TRUE);
  glClearColor(clear.r, clear.g, clear.b, clear.a);
  glClearDepthf(1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glBindVertexArray(d.vao);
  lighting.validate();
  const glm::vec3 key_dir = glm::normalize(lighting.key.direction_to_light);
  const glm::vec3 fill_dir = glm::normalize(lighting.fill.direction_to_light);
  for (Impl::Surface* p : {&d.per_pixel, &d.per_vertex[0], &d.per_vertex[1]}) {
    glUseProgram(p->id);
    glUniform3fv(p->u_key_dir, 1, glm::value_ptr(key_dir));
    glUniform3fv(p->u_key_colour, 1, glm::value_ptr(lighting.key.colour));
    glUniform3fv(p->u_fill_dir, 1, glm::value_ptr(fill_dir));
    glUniform3fv(p->u_fill_colour, 1, glm::value_ptr(lighting.fill.colour));
    glUniform3fv(p->u_ambient, 1, glm::value_ptr(lighting.ambient));
    glUniform1i(p->u_tex, 0);
  }

  auto attrib = [&](GLuint index, GLuint buffer, const void* data, size_t count, int comps, glm::vec4 fallback) {
    if (count == 0) {
      glDisableVertexAttribArray(index);
      glVertexAttrib4f(index, fallback.x, fallback.y, fallback.z, fallback.w);
      return;
    }
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(count * comps * sizeof(float)), data, GL_STREAM_DRAW);
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, comps, GL_FLOAT, GL_FALSE, 0, nullptr);
  };
  auto triangles = [&](size_t k) -> const std::vector<uint32_t>& { return drawn_triangles_of(items, k); };
  for (size_t k = 0; k < items.size(); ++k) {
    const DrawItem& it = items[k];
    if (!it.mesh) throw Error("render: draw item " + std::to_string(k) + " has no mesh");
    const Mesh& m = *it.mesh;
    m.validate("draw item " + std::to_string(k));
    const std::vector<uint32_t>& indices = triangles(k);
    if (it.indices) {
      if (indices.size() % 3 != 0) throw Error("render: draw item " + std::to_string(k) + ": index override count is not a multiple of 3");
      for (uint32_t i : indices)
        if (i >= m.positions.size()) throw Error("render: draw item " + std::to_string(k) + ": index override out of range");
    }
    if (indices.empty()) continue;
    if (it.shading != Shading::Unlit && it.shading != Shading::Lambert && it.shading != Shading::LambertPerVertex)
      throw Error("render: draw item " + std::to_string(k) + " has an unknown shading");
    const bool lit = it.shading != Shading::Unlit;
    if (lit && m.normals.empty())
      throw Error("render: draw item " + std::to_string(k) + " is lit but its mesh has no normals");
    GLuint tex = 0;
    if (it.texture_id != 0) {
      auto f = d.textures.find(it.texture_id);
      if (f == d.textures.end()) throw Error("render: draw item " + std::to_string(k) + " names unknown texture " + std::to_string(it.texture_id));
      if (m.uvs.empty()) throw Error("render: draw item " + std::to_string(k) + " is textured but its mesh has no uvs");
      tex = f->second;
    }
    const glm::mat4 mvp = mvp_of(it);
    const glm::mat3 nmat = glm::transpose(glm::inverse(glm::mat3(it.model)));
    // Posed on the GPU, an item is lit per pixel whatever it asks (face_deform.h).
    const Impl::Surface& surface = it.shading == Shading::LambertPerVertex && !it.deformed
                                       ? d.per_vertex[it.cull_back_faces ? 0 : 1]
                                       : d.per_pixel;
    glUseProgram(surface.id);
    glUniformMatrix4fv(surface.u_mvp, 1, GL_FALSE, glm::value_ptr(mvp));
    glUniformMatrix3fv(surface.u_nmat, 1, GL_FALSE, glm::value_ptr(nmat));
    glUniform1i(surface.u_has_tex, tex ? 1 : 0);
    glUniform1i(surface.u_lit, lit ? 1 : 0);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, tex);

    if (it.deformed) {
      if (!it.deform_state) throw Error("render: draw item " + std::to_string(k) + " is deformed but has no deform state");
      if (it.deformed->vertex_count() != m.positions.size())
        throw Error("render: draw item " + std::to_string(k) + ": its deformed mesh has " +
                    std::to_string(it.deformed->vertex_count()) + " vertices, its mesh " + std::to_string(m.positions.size()));
    } else {
      attrib(0, d.vbo[0], m.positions.data(), m.positions.size(), 3, glm::vec4(0));
      attrib(1, d.vbo[1], m.normals.data(), m.normals.size(), 3, glm::vec4(0, 0, 1, 0));
      attrib(2, d.vbo[2], m.uvs.data(), m.uvs.size(), 2, glm::vec4(0));
      attrib(3, d.vbo[3], m.colours.data(), m.colours.size(), 4, glm::vec4(1));
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.ibo);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)),
                   indices.data(), GL_STREAM_DRAW);
    }

    if (it.depth_test) glEnable(GL_DEPTH_TEST); else glDisable(GL_DEPTH_TEST);
    if (it.cull_back_faces) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
    // An opaque item needs no blending: the rasteriser then never reads the target back.
    if (it.blend == Blend::Opaque) glDisable(GL_BLEND); else glEnable(GL_BLEND);
    if (it.blend == Blend::Additive) glBlendFunc(GL_ONE, GL_ONE);
    else glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    if (it.deformed) {
      DeformDraw::draw(*it.deformed, *it.deform_state,
                       DrawUniforms{mvp, nmat, tex != 0, lit, key_dir, lighting.key.colour,
                                    fill_dir, lighting.fill.colour, lighting.ambient},
                       it.indices, false);
      glBindVertexArray(d.vao);
      continue;
    }
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT, nullptr);
  }
  // Silhouette: the colour is read back now, so the coverage is needed at its outline
  // only.
  const bool half = d.read_type == GL_HALF_FLOAT;
  auto read_colour = [&] {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, d.fbo);
    const int type = half ? CV_16FC4 : CV_32FC4;
    if (d.readback.type() != type || d.readback.empty())
      d.readback.create(1, d.width * d.scale() * d.height * d.scale(), type);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, w, h, GL_RGBA, d.read_type, d.readback.data);
    check_gl("render");
    return d.readback.colRange(0, w * h).reshape(0, h);
  };
  cv::Mat gl_rows;  // the readback: the image's rows top first (drawn upside down)
  OutlineMask outline;          // Silhouette: the single-sampled colour's outline
  std::vector<float> coverage;  // and its coverage, per outline pixel
  bool coverage_by_gl = false;
  Clock::time_point coverage_start;
  d.times.coverage_triangles = 0;
  d.times.colour_pass_us = d.times.colour_readback_us = 0;
  if (d.silhouette()) {
    glFinish();
    const auto tc = Clock::now();
    d.times.colour_pass_us = us(t0, tc);
    gl_rows = read_colour();
    outline = outline_mask(gl_rows);
    coverage_start = Clock::now();
    d.times.colour_readback_us = us(tc, coverage_start);
    coverage_by_gl = !d.options.coverage_on_cpu ||
                     std::any_of(items.begin(), items.end(), [](const DrawItem& it) { return it.deformed != nullptr; });
    if (!coverage_by_gl) {
      // The samples of the outline's pixels, counted on the CPU against the triangles
      // near it: no multisample target to clear, draw, resolve and read back.
      d.sample_bits.assign(static_cast<size_t>(w) * h, 0);
      const std::vector<glm::vec2> samples = sample_positions(d.options.antialias);
      for (size_t k = 0; k < items.size() && !coverage_by_gl; ++k) {
        const DrawItem& it = items[k];
        const NearOutline near = triangles_near_outline(it.mesh->positions, coverage_triangles_of(items, k), mvp_of(it), w, h, outline);
        coverage_by_gl = near.clipped;
        if (!coverage_by_gl)
          d.times.coverage_triangles += count_outline_samples(near, it.cull_back_faces, FrontFace::Clockwise, outline,
                                                              samples, d.sample_bits);
      }
      if (!coverage_by_gl) {
        coverage.resize(outline.pixels.size());
        const auto n = static_cast<float>(samples.size());
        for (size_t k = 0; k < outline.pixels.size(); ++k)
          coverage[k] = static_cast<float>(std::popcount(d.sample_bits[outline.pixels[k]])) / n;
      } else {
        d.times.coverage_triangles = 0;  // a triangle is clipped: GL counts them all
      }
    }
  }
  if (coverage_by_gl) {
    // The silhouette's coverage drawn by GL: the same triangles, culled the same way,
    // with no depth test (which triangle shows does not change whether a sample is
    // covered), no shading and no blending, into the 8-bit multisample target; narrowed
    // to the triangles whose screen box touches the outline.
    std::vector<std::vector<uint32_t>> narrowed(items.size());
    glBindFramebuffer(GL_FRAMEBUFFER, d.cov_ms_fbo);
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    glUseProgram(d.cov_program);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    for (GLuint index : {1u, 2u, 3u}) glDisableVertexAttribArray(index);
    for (size_t k = 0; k < items.size(); ++k) {
      const DrawItem& it = items[k];
      const std::vector<uint32_t>* given = &coverage_triangles_of(items, k);
      const glm::mat4 mvp = mvp_of(it);
      if (d.options.coverage_at_outline_only && !it.deformed) {
        for (const NearOutline::Triangle& tri : triangles_near_outline(it.mesh->positions, *given, mvp, w, h, outline).triangles)
          narrowed[k].insert(narrowed[k].end(), given->begin() + tri.first, given->begin() + tri.first + 3);
        given = &narrowed[k];
      }
      const std::vector<uint32_t>& indices = *given;
      if (indices.empty()) continue;
      d.times.coverage_triangles += indices.size() / 3;
      if (it.deformed) {
        if (it.cull_back_faces) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
        DeformDraw::draw(*it.deformed, *it.deform_state, DrawUniforms{mvp},
                         it.coverage_indices ? it.coverage_indices : it.indices, true);
        glUseProgram(d.cov_program);
        glBindVertexArray(d.vao);
        continue;
      }
      glUniformMatrix4fv(d.cov_u_mvp, 1, GL_FALSE, glm::value_ptr(mvp));
      attrib(0, d.vbo[0], it.mesh->positions.data(), it.mesh->positions.size(), 3, glm::vec4(0));
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, d.ibo);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)),
                   indices.data(), GL_STREAM_DRAW);
      if (it.cull_back_faces) glEnable(GL_CULL_FACE); else glDisable(GL_CULL_FACE);
      glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT, nullptr);
    }
  }
  if (!d.silhouette() || coverage_by_gl) glFinish();
  const auto t1 = Clock::now();
  d.times.coverage_pass_us = d.silhouette() ? us(coverage_start, t1) : 0;
  d.times.coverage_by_gl = coverage_by_gl;
  if (d.msaa() || coverage_by_gl) {
    // The resolve averages each pixel's samples: coverage-weighted colour and alpha, or
    // the silhouette's coverage alone.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, d.msaa() ? d.ms_fbo : d.cov_ms_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, d.msaa() ? d.fbo : d.cov_fbo);
    glDisable(GL_SCISSOR_TEST);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glFinish();
  }
  const auto t2 = Clock::now();
  if (!d.silhouette()) {
    gl_rows = read_colour();
  } else {
    if (coverage_by_gl) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, d.cov_fbo);
      const int channels = d.cov_read_format == GL_RED ? 1 : 4;
      d.cov_readback.resize(static_cast<size_t>(w) * h * channels);
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadPixels(0, 0, w, h, d.cov_read_format, GL_UNSIGNED_BYTE, d.cov_readback.data());
      check_gl("reading the silhouette coverage");
      coverage.resize(outline.pixels.size());
      for (size_t k = 0; k < outline.pixels.size(); ++k)
        coverage[k] = static_cast<float>(d.cov_readback[static_cast<size_t>(outline.pixels[k]) * channels]) / 255.0f;
    }
    blend_outline(gl_rows, outline, coverage);
    d.drawn_rect = blended_bounds(outline, coverage);
  }
  const int out_type = d.options.precision == Precision::Half ? CV_16FC4 : CV_32FC4;
  if (d.scale() > 1) {
    cv::Mat full = gl_rows;
    if (full.depth() != CV_32F) full.convertTo(full, CV_32F);  // cv::resize has no half path
    cv::resize(full, d.converted, cv::Size(d.view_w, d.view_h), 0, 0, cv::INTER_AREA);
    if (out_type == CV_16FC4) d.converted.convertTo(d.converted, CV_16F);
    d.pixels = d.converted;
  } else if (gl_rows.type() != out_type) {
    gl_rows.convertTo(d.converted, CV_MAT_DEPTH(out_type));  // a half target the driver read as float
    d.pixels = d.converted;
  } else {
    d.pixels = gl_rows;  // the readback itself, until the next draw
  }
  d.times.draw_us = us(t0, t1);
  d.times.resolve_us = us(t1, t2);
  d.times.readback_us = us(t2, Clock::now());
  return d.pixels;
}

}  // namespace faceover::render
