// The generic head's neutral texture: colours painted in 3-D (sRGB values converted by
// OCIO into the working space) and baked into the unwrap by the renderer; the iris
// painted per texel; low-frequency blotches and grain. docs/modelling.md "Texture".
#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "faceover/colour/colour.h"
#include "generic_head_parts.h"

namespace faceover::model::generic {
namespace {

// The neutral skin texture: colours painted on the vertices in 3-D (sRGB values,
// converted by OCIO into the working space), baked into the unwrap by the renderer.
struct Paint {
  const colour::Processor* to_linear;
  glm::vec4 lin(float r, float g, float b) const {
    float rgb[3] = {r / 255.0f, g / 255.0f, b / 255.0f};
    to_linear->apply_rgb(rgb);
    return {rgb[0], rgb[1], rgb[2], 1.0f};
  }
};

glm::vec4 skin_colour(const Paint& paint, glm::vec3 p, bool ear, bool rim) {
  const glm::vec4 skin = paint.lin(214, 168, 146), rosy = paint.lin(206, 140, 124), lip = paint.lin(184, 116, 108),
                  brow = paint.lin(92, 66, 52), hair = paint.lin(72, 52, 40), dark = paint.lin(112, 70, 62),
                  lash = paint.lin(45, 34, 30);
  glm::vec4 c = skin;
  const float x = p.x, ax = std::abs(x), y = p.y;
  if (ear) {
    // Concha and the inside of the helix a little darker and redder.
    return glm::mix(skin, rosy, 0.35f);
  }
  const bool front = p.z > 0.02f;
  if (front) {
    c = glm::mix(c, rosy, 0.45f * gauss2(ax, y, 0.043f, -0.035f, 0.013f, 0.014f));  // cheeks
    c = glm::mix(c, rosy, 0.25f * gauss2(x, y, 0.0f, -0.030f, 0.006f, 0.008f));     // nose tip
    // Lips (vermilion) as two soft ellipses either side of the mouth line.
    const float up = std::hypot(x / 0.0250f, (y + 0.0575f) / 0.0048f);
    const float dn = std::hypot(x / 0.0225f, (y + 0.0670f) / 0.0058f);
    const float lipw = std::max(1 - smoothstep(0.75f, 1.05f, up), 1 - smoothstep(0.75f, 1.05f, dn));
    c = glm::mix(c, lip, 0.85f * lipw);
    // Brows: an arc over each eye.
    if (ax > 0.010f && ax < 0.060f) {
      const float t = (ax - 0.012f) / 0.046f;
      const float yc = 0.0165f + 0.0075f * std::sin(std::clamp(t, 0.0f, 1.0f) * kPi * 0.85f);
      const float thick = 0.0034f * (1.1f - 0.6f * t);
      const float bw = (1 - smoothstep(0.6f, 1.0f, std::abs(y - yc) / thick)) * smoothstep(0.010f, 0.016f, ax) *
                       (1 - smoothstep(0.053f, 0.060f, ax));
      c = glm::mix(c, brow, 0.85f * bw);
    }
    // Nostrils on the underside of the nose.
    c = glm::mix(c, dark, 0.9f * gauss2(ax, y, 0.0085f, -0.0425f, 0.0030f, 0.0018f));
    // Lashes along the upper lid rim, pink lower rim.
    const float rho = eye_rho(x, y);
    // Soft-edged and narrow: the paint is evaluated on positions interpolated over
    // the lid's 2 mm triangles, so a hard or wide band showed their staircase, and a
    // shutting lid stretched it over the whole eye.
    const float rim_band = rim ? 1.0f : 1.0f - smoothstep(1.0f, 1.12f, rho);
    c = glm::mix(c, y > kEyeY ? lash : rosy, (y > kEyeY ? 0.8f : 0.4f) * rim_band);
    if (y > kEyeY) c = glm::mix(c, dark, 0.18f * gauss(rho - 1.45f, 0.18f));
  }
  // Short hair: above a hairline that runs from the forehead over the temples and
  // ears down to the nape.
  const float th = std::abs(cylinder_angle_rad(p));  // 0 front .. pi back
  float hairline;
  if (th < 0.55f) hairline = 0.062f - 0.004f * std::cos(th * 6);
  else if (th < 1.45f) hairline = 0.062f - 0.040f * smoothstep(0.55f, 1.45f, th);
  else if (th < 1.85f) hairline = 0.022f - 0.020f * smoothstep(1.45f, 1.85f, th);  // above the ear
  else hairline = 0.002f - 0.080f * smoothstep(1.85f, 2.6f, th);                     // down to the nape
  const float hw = smoothstep(hairline - 0.003f, hairline + 0.004f, y);
  c = glm::mix(c, hair, hw);
  // The neck a touch paler.
  c = glm::mix(c, paint.lin(220, 178, 158), 0.5f * (1 - smoothstep(-0.17f, -0.12f, y)) * (1 - hw));
  return c;
}

void fill_gutters(cv::Mat& rgba) {
  // Spread covered texels into the empty gutter so bilinear lookups at island edges
  // never see black: repeated normalised box filters of (colour * alpha, alpha).
  for (int pass = 0; pass < 12; ++pass) {
    cv::Mat blurred;
    cv::blur(rgba, blurred, cv::Size(3, 3));
    bool any_empty = false;
    for (int y = 0; y < rgba.rows; ++y)
      for (int x = 0; x < rgba.cols; ++x) {
        cv::Vec4f& p = rgba.at<cv::Vec4f>(y, x);
        if (p[3] >= 0.999f) continue;
        const cv::Vec4f q = blurred.at<cv::Vec4f>(y, x);
        if (q[3] > 1e-4f) {
          // Un-premultiply the neighbourhood average, then take it as opaque.
          p = cv::Vec4f(q[0] / q[3], q[1] / q[3], q[2] / q[3], 1.0f) * 1.0f;
        } else {
          any_empty = true;
        }
      }
    if (!any_empty) break;
  }
  for (int y = 0; y < rgba.rows; ++y)
    for (int x = 0; x < rgba.cols; ++x) {
      cv::Vec4f& p = rgba.at<cv::Vec4f>(y, x);
      if (p[3] > 1e-4f && p[3] < 1.0f) p = cv::Vec4f(p[0] / p[3], p[1] / p[3], p[2] / p[3], 1.0f);
      if (p[3] <= 1e-4f) p = cv::Vec4f(0.5f, 0.3f, 0.25f, 1.0f);
    }
}


// Renders the meshes' vertex colours into their texture space (positions = uvs).
ImageRGBA bake_vertex_colours(const std::vector<const render::Mesh*>& meshes,
                                  const std::vector<std::vector<glm::vec4>>& colours, int size_px,
                                  bool fill = true) {
  render::Renderer r(size_px, size_px);
  std::vector<render::Mesh> uv_meshes(meshes.size());
  std::vector<render::DrawItem> items;
  for (size_t k = 0; k < meshes.size(); ++k) {
    render::Mesh& um = uv_meshes[k];
    um.positions.reserve(meshes[k]->uvs.size());
    for (const auto& uv : meshes[k]->uvs) um.positions.push_back({uv.x, uv.y, 0.0f});
    um.colours = colours[k];
    um.indices = meshes[k]->indices;
  }
  for (const auto& um : uv_meshes) {
    render::DrawItem it;
    it.mesh = &um;
    it.shading = render::Shading::Unlit;
    it.depth_test = false;
    items.push_back(it);
  }
  ImageRGBA img = r.render(items, render::Camera::plane(0, 1, 0, 1));
  if (fill) {
    cv::Mat m(img.height_px, img.width_px, CV_32FC4, img.pixels.data());
    fill_gutters(m);
  }
  return img;
}
}  // namespace

void paint_texture(Head& head, const SkinBuild& skin, int size_px) {
  const render::Mesh& skin_mesh = head.part(Part::Skin).mesh;
  const colour::ColourConfig config = colour::ColourConfig::load(colour::kDefaultConfigUri);
  const colour::Processor to_linear = config.processor("srgb_texture", config.working_space());
  Paint paint{&to_linear};
  std::vector<std::vector<glm::vec4>> colours;
  std::vector<const render::Mesh*> meshes;
  for (size_t k = 0; k < head.parts.size(); ++k) {
    const auto& hp = head.parts[k];
    glm::vec4 c = paint.lin(236, 230, 214);
    if (hp.part == Part::Tongue) c = paint.lin(176, 92, 92);
    if (hp.part == Part::MouthCavity) c = paint.lin(62, 24, 26);
    if (hp.part == Part::LeftEyeSocket || hp.part == Part::RightEyeSocket) c = paint.lin(190, 118, 112);  // conjunctiva
    if (hp.part == Part::Skin) c = paint.lin(214, 168, 146);
    colours.emplace_back(hp.mesh.positions.size(), c);
    meshes.push_back(&hp.mesh);
  }
  head.texture = bake_vertex_colours(meshes, colours, size_px);
  // The skin is painted per texel from its 3-D position: bake the positions (and an
  // ear flag) into texture space, then evaluate the paint there.
  {
    std::vector<glm::vec4> pos(skin_mesh.positions.size()), flag(skin_mesh.positions.size());
    for (size_t v = 0; v < skin_mesh.positions.size(); ++v) {
      pos[v] = glm::vec4(skin_mesh.positions[v], 1.0f);
      flag[v] = glm::vec4(skin.is_face_grid[v] ? 0.0f : 1.0f, 0, 0, 1);
    }
    const ImageRGBA position_map = bake_vertex_colours({&skin_mesh}, {pos}, size_px, false);
    const ImageRGBA ear_map = bake_vertex_colours({&skin_mesh}, {flag}, size_px, false);
    for (int y = 0; y < position_map.height_px; ++y)
      for (int x = 0; x < position_map.width_px; ++x) {
        const glm::vec4 q = render::to_vec4(position_map.pixel(x, y));
        if (q.a < 0.5f) continue;
        glm::vec4 c = skin_colour(paint, glm::vec3(q) / q.a, ear_map.pixel(x, y).r > 0.5f, false);
        head.texture.set(x, y, render::to_pixel(c));
      }
  }
  // The iris island, painted per texel: uv (0.5, 0.9) is the pupil, 0.09 in uv is
  // pi radians of eyeball.
  {
    ImageRGBA& texture = head.texture;
    const glm::vec4 sclera = paint.lin(232, 226, 218), iris_in = paint.lin(96, 70, 45), iris_out = paint.lin(60, 44, 30),
                    pupil = paint.lin(12, 10, 10), vein = paint.lin(214, 170, 160);
    const float iris_a = std::asin(0.0060f / kEyeR), pupil_a = std::asin(0.0022f / kEyeR);
    for (int y = 0; y < texture.height_px; ++y)
      for (int x = 0; x < texture.width_px; ++x) {
        const float u = (x + 0.5f) / texture.width_px, v = 1.0f - (y + 0.5f) / texture.height_px;
        const float r_uv = std::hypot(u - kEyeU, v - kEyeV);
        if (r_uv > 0.095f) continue;
        const float a = r_uv / 0.09f * kPi;
        glm::vec4 c = glm::mix(sclera, vein, 0.35f * smoothstep(0.9f, 1.8f, a));
        if (a < iris_a + 0.03f) {
          const float ang = std::atan2(v - kEyeV, u - kEyeU);
          const float streak = 0.5f + 0.5f * std::sin(ang * 37.0f) * std::sin(ang * 11.0f + 1.3f);
          glm::vec4 ic = glm::mix(iris_in, iris_out, smoothstep(pupil_a, iris_a, a) * 0.7f + 0.3f * streak);
          c = glm::mix(c, ic, 1 - smoothstep(iris_a - 0.03f, iris_a + 0.03f, a));
        }
        c = glm::mix(c, pupil, 1 - smoothstep(pupil_a - 0.02f, pupil_a + 0.02f, a));
        c.a = 1;
        texture.set(x, y, render::to_pixel(c));
      }
  }
  // Faint low-frequency blotches and fine grain so the skin is not plastic.
  {
    ImageRGBA& texture = head.texture;
    cv::Mat noise(texture.height_px, texture.width_px, CV_32F), fine(texture.height_px, texture.width_px, CV_32F);
    cv::RNG rng(20021);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
    rng.fill(fine, cv::RNG::NORMAL, 0.0, 1.0);
    cv::GaussianBlur(noise, noise, cv::Size(0, 0), texture.width_px / 160.0);
    cv::normalize(noise, noise, -1.0, 1.0, cv::NORM_MINMAX);
    cv::GaussianBlur(fine, fine, cv::Size(0, 0), 0.8);
    for (int y = 0; y < texture.height_px; ++y)
      for (int x = 0; x < texture.width_px; ++x) {
        const float v = 1.0f - (y + 0.5f) / texture.height_px;
        if (v > kHeadV1 && (x + 0.5f) / texture.width_px > 0.43f) continue;  // islands of eyes, teeth keep clean
        glm::vec4 c = render::to_vec4(texture.pixel(x, y));
        const float g = 1.0f + 0.06f * noise.at<float>(y, x) + 0.025f * fine.at<float>(y, x);
        c.r *= g;
        c.g *= g * (1.0f - 0.01f * noise.at<float>(y, x));
        c.b *= g;
        texture.set(x, y, render::to_pixel(c));
      }
  }
}

}  // namespace faceover::model::generic
