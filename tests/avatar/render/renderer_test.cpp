// The EGL/GLES 3 offscreen renderer, headless on Mesa llvmpipe.
#include "faceover/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "faceover/support/error.h"

namespace faceover::render {
namespace {

Mesh quad(float x0, float y0, float x1, float y1, float z = 0, glm::vec4 colour = glm::vec4(1)) {
  Mesh m;
  m.positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  m.normals.assign(4, {0, 0, 1});
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.colours.assign(4, colour);
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

DrawItem unlit(const Mesh* m, uint32_t tex = 0, Blend blend = Blend::Over) {
  DrawItem it;
  it.mesh = m;
  it.texture_id = tex;
  it.shading = Shading::Unlit;
  it.blend = blend;
  it.depth_test = false;
  return it;
}

TEST(Renderer, OpensAHeadlessContext) {
  Renderer r(8, 8);
  EXPECT_FALSE(r.gl_renderer().empty());
  EXPECT_EQ(r.width_px(), 8);
}

TEST(Renderer, PlaneCameraMapsWorldRectangleOntoPixels) {
  Renderer r(40, 20);
  const Mesh left = quad(0, 0, 0.5f, 1, 0, {0.25f, 0.5f, 2.0f, 1.0f});  // left half, HDR blue
  const ImageRGBA img = r.render({unlit(&left)}, Camera::plane(0, 1, 0, 1));
  EXPECT_FLOAT_EQ(img.pixel(5, 10).r, 0.25f);
  EXPECT_FLOAT_EQ(img.pixel(5, 10).b, 2.0f) << "float target keeps values above 1";
  EXPECT_FLOAT_EQ(img.pixel(19, 0).a, 1.0f);
  EXPECT_FLOAT_EQ(img.pixel(20, 0).a, 0.0f);
  EXPECT_FLOAT_EQ(img.pixel(35, 19).a, 0.0f);
}

TEST(Renderer, TextureOriginIsBottomLeftAndRowsAreTopFirst) {
  Renderer r(2, 2);
  ImageRGBA tex(2, 2);
  tex.set(0, 0, {1, 0, 0, 1});  // top-left red
  tex.set(1, 0, {0, 1, 0, 1});  // top-right green
  tex.set(0, 1, {0, 0, 1, 1});  // bottom-left blue
  tex.set(1, 1, {1, 1, 1, 1});
  const uint32_t id = r.add_texture(tex);
  const Mesh q = quad(0, 0, 1, 1);
  const ImageRGBA img = r.render({unlit(&q, id)}, Camera::plane(0, 1, 0, 1));
  EXPECT_NEAR(img.pixel(0, 0).r, 1.0f, 1e-5f);
  EXPECT_NEAR(img.pixel(1, 0).g, 1.0f, 1e-5f);
  EXPECT_NEAR(img.pixel(0, 1).b, 1.0f, 1e-5f);
  EXPECT_NEAR(img.pixel(0, 1).r, 0.0f, 1e-5f);
  r.remove_texture(id);
  EXPECT_THROW(r.render({unlit(&q, id)}, Camera::plane(0, 1, 0, 1)), Error);
}

TEST(Renderer, PremultipliedOverAndAdditiveBlending) {
  Renderer r(4, 4);
  const Mesh base = quad(0, 0, 1, 1, 0, {0, 0, 1, 1});
  const Mesh half_red = quad(0, 0, 1, 1, 0, {0.5f, 0, 0, 0.5f});  // premultiplied 50% red
  ImageRGBA img = r.render({unlit(&base), unlit(&half_red)}, Camera::plane(0, 1, 0, 1));
  EXPECT_NEAR(img.pixel(2, 2).r, 0.5f, 1e-6f);
  EXPECT_NEAR(img.pixel(2, 2).b, 0.5f, 1e-6f);
  EXPECT_NEAR(img.pixel(2, 2).a, 1.0f, 1e-6f);
  const Mesh a = quad(0, 0, 1, 1, 0, {0.25f, 0.25f, 0.25f, 0.25f}), b = quad(0, 0, 1, 1, 0, {0.5f, 0.5f, 0.5f, 0.75f});
  img = r.render({unlit(&a, 0, Blend::Additive), unlit(&b, 0, Blend::Additive)}, Camera::plane(0, 1, 0, 1));
  EXPECT_NEAR(img.pixel(1, 1).g, 0.75f, 1e-6f);
  EXPECT_NEAR(img.pixel(1, 1).a, 1.0f, 1e-6f);
}

TEST(Renderer, DepthTestKeepsTheNearerSurface) {
  Renderer r(4, 4);
  const Mesh near_q = quad(-1, -1, 1, 1, 0.5f, {1, 0, 0, 1}), far_q = quad(-1, -1, 1, 1, -0.5f, {0, 1, 0, 1});
  DrawItem a = unlit(&near_q), b = unlit(&far_q);
  a.depth_test = b.depth_test = true;
  const Camera cam = Camera::orthographic({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 2, 2, 0.1f, 5);
  const ImageRGBA img = r.render({a, b}, cam);
  EXPECT_FLOAT_EQ(img.pixel(2, 2).r, 1.0f);
  EXPECT_FLOAT_EQ(img.pixel(2, 2).g, 0.0f);
}

TEST(Renderer, LambertShadingFollowsTheAngleToTheLight) {
  Renderer r(4, 4);
  const Mesh q = quad(-1, -1, 1, 1);
  DrawItem it = unlit(&q);
  it.shading = Shading::Lambert;
  const Lighting light = Lighting::single({0, std::sin(1.0f), std::cos(1.0f)}, 0.2f);  // 1 rad from the normal
  const Camera cam = Camera::orthographic({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 2, 2, 0.1f, 5);
  const ImageRGBA img = r.render({it}, cam, glm::vec4(0), light);
  EXPECT_NEAR(img.pixel(1, 1).r, 0.2f + 0.8f * std::cos(1.0f), 1e-4f);
  EXPECT_FLOAT_EQ(img.pixel(1, 1).a, 1.0f);
}

TEST(Renderer, SupersamplingAveragesEdgeCoverage) {
  Renderer r(2, 1, 4);
  const Mesh q = quad(0, 0, 0.625f, 1);  // covers 1.25 px of 2
  const ImageRGBA img = r.render({unlit(&q)}, Camera::plane(0, 1, 0, 1));
  EXPECT_FLOAT_EQ(img.pixel(0, 0).a, 1.0f);
  EXPECT_NEAR(img.pixel(1, 0).a, 0.25f, 1e-6f);
}

TEST(Renderer, MultisamplingAntialiasesEdgesLikeSupersampling) {
  // A slanted edge over a 32x32 target: multisampled coverage must be fractional along
  // it and close to the 4x4-supersampled coverage (4 samples cannot match 16 exactly,
  // so per pixel within 0.25 and the total area within 1 %).
  Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0.2f, 1, 0}};
  tri.colours.assign(3, glm::vec4(1));
  tri.indices = {0, 1, 2};
  Renderer ms(32, 32, TargetOptions{2, Antialiasing::Multisample, Precision::Float32});
  Renderer ss(32, 32, 4);
  EXPECT_EQ(ms.samples(), 4) << "llvmpipe offers 4 samples";
  const ImageRGBA a = ms.render({unlit(&tri)}, Camera::plane(0, 1, 0, 1));
  const ImageRGBA b = ss.render({unlit(&tri)}, Camera::plane(0, 1, 0, 1));
  int partial = 0;
  double area_ms = 0, area_ss = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const float am = a.pixel(x, y).a;
      if (am > 0.05f && am < 0.95f) ++partial;
      EXPECT_NEAR(am, b.pixel(x, y).a, 0.26f) << x << "," << y;
      area_ms += am;
      area_ss += b.pixel(x, y).a;
    }
  EXPECT_GE(partial, 32) << "the slanted edge has a partly covered pixel in each row";
  EXPECT_NEAR(area_ms, area_ss, 0.01 * area_ss);
  EXPECT_NEAR(area_ss, 0.5 * 32 * 32, 4.0);
}

TEST(Renderer, SilhouetteAntialiasingMatchesMultisamplingOnTheOutline) {
  // The same slanted edge: the silhouette mode's coverage is the multisampled one
  // (same 4 samples, same triangles), within 8-bit rounding, and its colour on the
  // outline is the surface's own colour (unpremultiplied), including the pixels whose
  // centre the triangle misses, which take their neighbours' colour.
  Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0.2f, 1, 0}};
  tri.colours.assign(3, glm::vec4(0.3f, 0.6f, 0.9f, 1.0f));
  tri.indices = {0, 1, 2};
  Renderer ms(32, 32, TargetOptions{2, Antialiasing::Multisample, Precision::Float32});
  Renderer sil(32, 32, TargetOptions{2, Antialiasing::Silhouette, Precision::Float32});
  Renderer one(32, 32, TargetOptions{1, Antialiasing::Silhouette, Precision::Float32});
  EXPECT_EQ(sil.samples(), 4);
  EXPECT_EQ(one.samples(), 1);
  const ImageRGBA a = ms.render({unlit(&tri)}, Camera::plane(0, 1, 0, 1));
  const ImageRGBA b = sil.render({unlit(&tri)}, Camera::plane(0, 1, 0, 1));
  const ImageRGBA c = one.render({unlit(&tri)}, Camera::plane(0, 1, 0, 1));
  int partial = 0, filled_outside = 0, hard = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const PixelRGBA p = b.pixel(x, y);
      EXPECT_NEAR(p.a, a.pixel(x, y).a, 1.0f / 255 + 1e-4f) << x << "," << y;
      const float hard_a = c.pixel(x, y).a;
      EXPECT_TRUE(hard_a == 0.0f || hard_a == 1.0f) << "antialias 1 draws hard edges";
      if (hard_a > 0 && hard_a < 1) ++hard;
      if (p.a > 0.05f && p.a < 0.95f) {
        ++partial;
        EXPECT_NEAR(p.r / p.a, 0.3f, 1e-3f) << x << "," << y;
        EXPECT_NEAR(p.g / p.a, 0.6f, 1e-3f) << x << "," << y;
        EXPECT_NEAR(p.b / p.a, 0.9f, 1e-3f) << x << "," << y;
        if (hard_a == 0) ++filled_outside;
      }
    }
  EXPECT_GE(partial, 32) << "the slanted edge has a partly covered pixel in each row";
  EXPECT_GT(filled_outside, 0) << "pixels whose centre was missed still get their coverage";
  EXPECT_EQ(hard, 0);
}

TEST(Renderer, SilhouetteAntialiasingLeavesTheInteriorAsDrawnSingleSampled) {
  // Two overlapping opaque quads, one in front: inside the silhouette every pixel is the
  // single-sampled colour (bit for bit), so only the outline is touched.
  const Mesh back = quad(0.1f, 0.1f, 0.9f, 0.9f);
  const Mesh front = quad(0.3f, 0.3f, 0.7f, 0.7f, 0.5f, {0.5f, 0.25f, 0.125f, 1.0f});
  Renderer sil(40, 40, TargetOptions{2, Antialiasing::Silhouette, Precision::Half});
  Renderer one(40, 40, TargetOptions{1, Antialiasing::Silhouette, Precision::Half});
  DrawItem b = unlit(&back), f = unlit(&front);
  b.blend = f.blend = Blend::Opaque;
  const Camera cam = Camera::orthographic({0.5f, 0.5f, 2}, {0.5f, 0.5f, 0}, {0, 1, 0}, 1, 1, 0.1f, 5);
  cv::Mat s, o;
  sil.render_pixels({b, f}, cam).convertTo(s, CV_32F);
  one.render_pixels({b, f}, cam).convertTo(o, CV_32F);
  for (int y = 6; y < 34; ++y)
    for (int x = 6; x < 34; ++x)
      for (int k = 0; k < 4; ++k) ASSERT_EQ(s.at<cv::Vec4f>(y, x)[k], o.at<cv::Vec4f>(y, x)[k]) << x << "," << y;
  EXPECT_FLOAT_EQ(s.at<cv::Vec4f>(20, 20)[0], 0.5f) << "the front quad is on top";
  EXPECT_EQ(s.at<cv::Vec4f>(1, 1)[3], 0.0f);
}

// A square of n x n cells, two triangles each, counter-clockwise seen from +z.
Mesh grid(float x0, float y0, float x1, float y1, float z, int n, glm::vec4 colour) {
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float u = static_cast<float>(i) / n, v = static_cast<float>(j) / n;
      m.positions.emplace_back(x0 + (x1 - x0) * u, y0 + (y1 - y0) * v, z);
      m.normals.emplace_back(0, 0, 1);
      m.colours.push_back(colour);
    }
  auto at = [&](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i, j + 1)});
  return m;
}

// A tessellated square turned off the pixel grid with a smaller one in front, inside
// its outline, both opaque, depth-tested and culled, seen from +z.
struct TurnedSquares {
  Mesh back = grid(-0.6f, -0.6f, 0.6f, 0.6f, 0, 24, {0.8f, 0.5f, 0.3f, 1});
  Mesh front = grid(-0.25f, -0.25f, 0.25f, 0.25f, 0.5f, 10, {0.2f, 0.4f, 0.9f, 1});
  DrawItem b = unlit(&back), f = unlit(&front);
  Camera cam = Camera::orthographic({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 2, 2, 0.1f, 5);
  TurnedSquares() {
    for (DrawItem* it : {&b, &f}) {
      it->blend = Blend::Opaque;
      it->depth_test = true;
      it->cull_back_faces = true;
      it->model = glm::mat4(glm::mat3(std::cos(0.3f), std::sin(0.3f), 0, -std::sin(0.3f), std::cos(0.3f), 0, 0, 0, 1));
    }
  }
  TurnedSquares(const TurnedSquares&) = delete;  // the items point at the meshes
  TurnedSquares& operator=(const TurnedSquares&) = delete;
};

TEST(Renderer, SilhouetteCoverageDrawnOnlyAtTheOutlineGivesTheSamePixels) {
  // A tessellated square turned off the pixel grid with a smaller one in front, inside
  // its outline: narrowed to the outline, the coverage pass draws a thin ring of the
  // back square's triangles and none of the front one's, and every pixel is the same
  // bit for bit as when it draws them all.
  const TurnedSquares sq;
  const DrawItem &b = sq.b, &f = sq.f;
  const Mesh& back = sq.back;
  const Mesh& front = sq.front;
  const Camera& cam = sq.cam;
  TargetOptions narrowed{2, Antialiasing::Silhouette, Precision::Half};
  narrowed.coverage_on_cpu = false;  // the GL pass's narrowing (what `deformed` items use)
  TargetOptions every = narrowed;
  every.coverage_at_outline_only = false;
  Renderer rn(96, 96, narrowed), re(96, 96, every);
  cv::Mat n, e;
  rn.render_pixels({b, f}, cam).convertTo(n, CV_32F);
  re.render_pixels({b, f}, cam).convertTo(e, CV_32F);
  int partial = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      for (int k = 0; k < 4; ++k) ASSERT_EQ(n.at<cv::Vec4f>(y, x)[k], e.at<cv::Vec4f>(y, x)[k]) << x << "," << y;
      const float a = n.at<cv::Vec4f>(y, x)[3];
      partial += a > 0.05f && a < 0.95f ? 1 : 0;
    }
  EXPECT_GT(partial, 100) << "the turned outline is antialiased";
  const size_t all = (back.indices.size() + front.indices.size()) / 3;
  EXPECT_EQ(re.last_times().coverage_triangles, all);
  EXPECT_GT(rn.last_times().coverage_triangles, 0u);
  EXPECT_LT(rn.last_times().coverage_triangles, all / 4) << "only a ring along the outline";
  // Off the outline only: the front square's triangles are far inside it.
  Renderer rf(96, 96, narrowed);
  (void)rf.render_pixels({b}, cam);
  EXPECT_EQ(rn.last_times().coverage_triangles, rf.last_times().coverage_triangles)
      << "no triangle of the front square is drawn";
}

TEST(Renderer, LastDrawnRectIsTheBoundingBoxOfThePixelsWithAlpha) {
  // The turned squares, moved off centre so the box is not the image's, through every
  // antialiasing method and both precisions, into a viewport narrower than the target:
  // the rectangle the renderer reports is exactly the box of the returned image's
  // pixels with alpha > 0 (found here by brute force), antialiased edge included.
  TurnedSquares sq;
  sq.b.model = glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, -0.15f, 0.0f)) * sq.b.model;
  sq.f.model = sq.b.model;
  for (Antialiasing method : {Antialiasing::Silhouette, Antialiasing::Multisample, Antialiasing::Supersample})
    for (Precision precision : {Precision::Half, Precision::Float32}) {
      Renderer r(128, 112, TargetOptions{2, method, precision});
      r.set_viewport(100, 96);
      cv::Mat img;
      r.render_pixels({sq.b, sq.f}, sq.cam).convertTo(img, CV_32F);
      ASSERT_EQ(img.size(), cv::Size(100, 96));
      int x0 = img.cols, y0 = img.rows, x1 = -1, y1 = -1;
      for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x)
          if (img.at<cv::Vec4f>(y, x)[3] > 0) {
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
          }
      ASSERT_GE(x1, 0);
      const cv::Rect want(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
      EXPECT_GT(want.x, 0) << "the squares do not reach the image's left edge";
      EXPECT_LT(want.br().y, img.rows) << "nor its bottom";
      EXPECT_EQ(r.last_drawn_rect(), want) << "method " << static_cast<int>(method) << " precision "
                                           << static_cast<int>(precision);
    }
  Renderer empty(64, 64, TargetOptions{2, Antialiasing::Silhouette, Precision::Half});
  (void)empty.render_pixels({}, sq.cam);
  EXPECT_TRUE(empty.last_drawn_rect().empty()) << "nothing drawn, no rectangle";
}

TEST(Renderer, AnImageItReturnedOutlivesTheRenderer) {
  // The plugin retires a context (and its Renderer) while the tile that context drew is
  // still held: the image must own a share of its memory, not point into a buffer the
  // Renderer frees. Kept past the renderer's end and another renderer's draw, it reads
  // as it did.
  TurnedSquares sq;
  cv::Mat kept, copy;
  {
    Renderer r(96, 96, TargetOptions{2, Antialiasing::Silhouette, Precision::Half});
    kept = r.render_pixels({sq.b, sq.f}, sq.cam);
    copy = kept.clone();
  }
  EXPECT_NE(kept.u, nullptr) << "the image shares its memory's ownership";
  Renderer other(96, 96, TargetOptions{2, Antialiasing::Silhouette, Precision::Half});
  (void)other.render_pixels({sq.f}, sq.cam);
  cv::Mat a, b;
  kept.convertTo(a, CV_32F);
  copy.convertTo(b, CV_32F);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(Renderer, SilhouetteCoverageCountedOnTheCpuMatchesTheMultisamplePass) {
  // The turned squares again, both ways: the outline's samples counted on the CPU and
  // GL's 4x multisample pass give the same coverage (a sample lying within the
  // rasteriser's fixed-point snap of an edge may fall either way: at most one sample,
  // at few pixels), and the interior is the same bit for bit.
  const TurnedSquares sq;
  const DrawItem &b = sq.b, &f = sq.f;
  const Camera& cam = sq.cam;
  TargetOptions cpu{2, Antialiasing::Silhouette, Precision::Half};
  TargetOptions gl = cpu;
  gl.coverage_on_cpu = false;
  Renderer rc(96, 96, cpu), rg(96, 96, gl);
  cv::Mat c, g;
  rc.render_pixels({b, f}, cam).convertTo(c, CV_32F);
  EXPECT_FALSE(rc.last_times().coverage_by_gl);
  EXPECT_GT(rc.last_times().coverage_triangles, 0u);
  rg.render_pixels({b, f}, cam).convertTo(g, CV_32F);
  EXPECT_TRUE(rg.last_times().coverage_by_gl);
  int partial = 0, differ = 0;
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const cv::Vec4f pc = c.at<cv::Vec4f>(y, x), pg = g.at<cv::Vec4f>(y, x);
      EXPECT_NEAR(pc[3], pg[3], 0.25f + 1.0f / 255 + 1e-3f) << x << "," << y;
      if (std::abs(pc[3] - pg[3]) > 1.0f / 255 + 1e-3f) ++differ;
      if (pg[3] > 0.05f && pg[3] < 0.95f) {
        ++partial;
        if (pc[3] > 0) {
          EXPECT_NEAR(pc[0] / pc[3], pg[0] / pg[3], 2e-3f) << "the outline keeps its colour";
        }
      }
      if (pg[3] == 1.0f) {  // inside, away from the outline
        for (int k = 0; k < 4; ++k) EXPECT_EQ(pc[k], pg[k]) << x << "," << y;
      }
    }
  EXPECT_GT(partial, 100) << "the turned outline is antialiased";
  EXPECT_LE(differ, partial / 50) << "the same samples fall inside, but for a rare one on an edge";
}

TEST(Renderer, SilhouetteCoverageFallsBackToTheGlPassWhereGlWouldClip) {
  // A triangle reaching through the near plane: GL clips it, so its coverage is GL's
  // (the CPU count would see the unclipped triangle): the same pixels as the GL pass.
  Mesh tri;
  tri.positions = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.1f, 0.6f, 2.5f}};
  tri.colours.assign(3, glm::vec4(0.5f, 0.5f, 0.5f, 1));
  tri.indices = {0, 1, 2};
  DrawItem it = unlit(&tri);
  const Camera cam = Camera::orthographic({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 2, 2, 0.1f, 5);
  TargetOptions cpu{2, Antialiasing::Silhouette, Precision::Float32};
  TargetOptions gl = cpu;
  gl.coverage_on_cpu = false;
  Renderer rc(48, 48, cpu), rg(48, 48, gl);
  const ImageRGBA a = rc.render({it}, cam), b = rg.render({it}, cam);
  EXPECT_TRUE(rc.last_times().coverage_by_gl);
  EXPECT_EQ(a.pixels, b.pixels);
  // Moved inside the depth range, the same triangle is counted on the CPU.
  tri.positions[2].z = 1.0f;
  (void)rc.render({it}, cam);
  EXPECT_FALSE(rc.last_times().coverage_by_gl);
}

TEST(Renderer, HalfTargetIsReadBackAsHalfWithinHalfPrecision) {
  Mesh tri;
  tri.positions = {{0, 0, 0}, {1, 0, 0}, {0.3f, 1, 0}};
  tri.colours = {{0.2f, 0.4f, 3.0f, 1.0f}, {0.7f, 0.1f, 0.5f, 1.0f}, {0.05f, 0.9f, 1.5f, 1.0f}};
  tri.indices = {0, 1, 2};
  Renderer half(24, 16, TargetOptions{2, Antialiasing::Multisample, Precision::Half});
  Renderer full(24, 16, TargetOptions{2, Antialiasing::Multisample, Precision::Float32});
  const cv::Mat h = half.render_pixels({unlit(&tri)}, Camera::plane(0, 1, 0, 1));
  ASSERT_EQ(h.type(), CV_16FC4);
  ASSERT_EQ(h.size(), cv::Size(24, 16));
  cv::Mat hf;
  h.convertTo(hf, CV_32F);
  const ImageRGBA f = full.render({unlit(&tri)}, Camera::plane(0, 1, 0, 1));
  int covered = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 24; ++x)
      for (int c = 0; c < 4; ++c) {
        const float want = f.at(x, y)[c];
        EXPECT_NEAR(hf.at<cv::Vec4f>(y, x)[c], want, 1e-3f + std::abs(want) * 2e-3f) << x << "," << y << " c" << c;
        if (c == 3 && want > 0) ++covered;
      }
  EXPECT_GT(covered, 24 * 16 / 4);
  // Rows top first in both: the triangle's apex (x 0.3, top) is in the top row only
  // partly, its base fills the bottom row.
  EXPECT_GT(hf.at<cv::Vec4f>(15, 12)[3], 0.99f);
  EXPECT_EQ(hf.at<cv::Vec4f>(0, 23)[3], 0.0f);
}

TEST(Renderer, MalformedMeshesAndSizesAreRefusedWithTheField) {
  Mesh bad = quad(0, 0, 1, 1);
  bad.indices.push_back(7);
  try {
    bad.validate("m");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("index"), std::string::npos);
  }
  bad = quad(0, 0, 1, 1);
  bad.uvs.pop_back();
  EXPECT_THROW(bad.validate("m"), Error);
  EXPECT_THROW(Renderer(0, 10), Error);
  EXPECT_THROW(Renderer(10, 10, 9), Error);
  Renderer r(2, 2);
  Mesh no_normals = quad(0, 0, 1, 1);
  no_normals.normals.clear();
  DrawItem lit = unlit(&no_normals);
  lit.shading = Shading::Lambert;
  EXPECT_THROW(r.render({lit}, Camera::plane(0, 1, 0, 1)), Error);
}

TEST(Renderer, KeyFillAndAmbientAddInLinearLight) {
  Renderer r(4, 4);
  const Mesh q = quad(-1, -1, 1, 1);
  DrawItem it = unlit(&q);
  it.shading = Shading::Lambert;
  Lighting lighting;
  lighting.key = {{0, std::sin(1.0f), std::cos(1.0f)}, {0.6f, 0.5f, 0.4f}};
  lighting.fill = {{std::sin(0.5f), 0, std::cos(0.5f)}, {0.2f, 0.3f, 0.1f}};
  lighting.ambient = {0.05f, 0.1f, 0.15f};
  const Camera cam = Camera::orthographic({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 2, 2, 0.1f, 5);
  const PixelRGBA p = r.render({it}, cam, glm::vec4(0), lighting).pixel(1, 1);
  EXPECT_NEAR(p.r, 0.05f + 0.6f * std::cos(1.0f) + 0.2f * std::cos(0.5f), 1e-4f);
  EXPECT_NEAR(p.g, 0.10f + 0.5f * std::cos(1.0f) + 0.3f * std::cos(0.5f), 1e-4f);
  EXPECT_NEAR(p.b, 0.15f + 0.4f * std::cos(1.0f) + 0.1f * std::cos(0.5f), 1e-4f);
  // A light behind the surface adds nothing (max(0, n.l)); the surface is lit two-sided.
  lighting.fill.direction_to_light = {0, 0, -1};
  const PixelRGBA back = r.render({it}, cam, glm::vec4(0), lighting).pixel(1, 1);
  EXPECT_NEAR(back.r, 0.05f + 0.6f * std::cos(1.0f), 1e-4f);
}

TEST(Renderer, PerVertexLightingEqualsPerPixelOnAFlatSurfaceFrontAndBack) {
  Renderer r(4, 4);
  const Mesh q = quad(-1, -1, 1, 1);
  Lighting lighting;
  lighting.key = {{0, std::sin(1.0f), std::cos(1.0f)}, {0.6f, 0.5f, 0.4f}};
  lighting.fill = {{std::sin(0.5f), 0, -std::cos(0.5f)}, {0.2f, 0.3f, 0.1f}};  // lights the back
  for (float eye_z : {2.0f, -2.0f}) {
    const Camera cam = Camera::orthographic({0, 0, eye_z}, {0, 0, 0}, {0, 1, 0}, 2, 2, 0.1f, 5);
    DrawItem it = unlit(&q);
    it.shading = Shading::Lambert;
    const PixelRGBA want = r.render({it}, cam, glm::vec4(0), lighting).pixel(1, 1);
    it.shading = Shading::LambertPerVertex;
    const PixelRGBA got = r.render({it}, cam, glm::vec4(0), lighting).pixel(1, 1);
    EXPECT_NEAR(got.r, want.r, 1e-5f) << "eye z " << eye_z;
    EXPECT_NEAR(got.g, want.g, 1e-5f) << "eye z " << eye_z;
    EXPECT_NEAR(got.b, want.b, 1e-5f) << "eye z " << eye_z;
    EXPECT_GT(want.r, 0.05f);
  }
  // Seen from behind, the back side is lit by the fill alone (two-sided).
  const Camera back = Camera::orthographic({0, 0, -2}, {0, 0, 0}, {0, 1, 0}, 2, 2, 0.1f, 5);
  DrawItem it = unlit(&q);
  it.shading = Shading::LambertPerVertex;
  EXPECT_NEAR(r.render({it}, back, glm::vec4(0), lighting).pixel(1, 1).r, 0.2f * std::cos(0.5f) + 0.15f, 1e-4f);
}

// A lit sphere of n_lat x n_lon quads, with its smooth normals.
Mesh sphere(int n_lat, int n_lon) {
  Mesh m;
  for (int i = 0; i <= n_lat; ++i)
    for (int j = 0; j <= n_lon; ++j) {
      const float th = 3.14159265f * static_cast<float>(i) / static_cast<float>(n_lat);
      const float ph = 6.2831853f * static_cast<float>(j) / static_cast<float>(n_lon);
      const glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(0.9f * n);
      m.normals.push_back(n);
    }
  for (int i = 0; i < n_lat; ++i)
    for (int j = 0; j < n_lon; ++j) {
      const auto a = static_cast<uint32_t>(i * (n_lon + 1) + j), b = a + 1, c = a + static_cast<uint32_t>(n_lon + 1), d = c + 1;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  return m;
}

TEST(Renderer, PerVertexLightingStaysWithinABoundOfPerPixelWhereTrianglesAreAFewPixels) {
  // 160 px across: the fine sphere's triangles are 2-4 px, as the live head's at 1080p.
  Renderer r(160, 160);
  const Camera cam = Camera::orthographic({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 2, 2, 0.1f, 5);
  auto max_and_mean = [&](const Mesh& m) {
    DrawItem it = unlit(&m);
    it.depth_test = true;
    it.cull_back_faces = true;
    it.shading = Shading::Lambert;
    const ImageRGBA a = r.render({it}, cam);
    it.shading = Shading::LambertPerVertex;
    const ImageRGBA b = r.render({it}, cam);
    float worst = 0, sum = 0;
    int n = 0;
    for (int y = 0; y < 160; ++y)
      for (int x = 0; x < 160; ++x) {
        if (a.pixel(x, y).a < 1.0f) continue;
        const float d = std::abs(a.pixel(x, y).g - b.pixel(x, y).g);
        worst = std::max(worst, d);
        sum += d;
        ++n;
      }
    EXPECT_GT(n, 10000);
    return std::pair<float, float>(worst, sum / static_cast<float>(n));
  };
  const auto [fine_max, fine_mean] = max_and_mean(sphere(96, 192));
  EXPECT_LT(fine_max, 0.03f) << "of an albedo of 1, studio lights";
  EXPECT_LT(fine_mean, 0.003f);
  // The bound is tight enough to see Gouraud's facets where triangles are large.
  const auto [coarse_max, coarse_mean] = max_and_mean(sphere(8, 16));
  EXPECT_GT(coarse_max, 3 * fine_max);
  EXPECT_GT(coarse_mean, 3 * fine_mean);
}

TEST(Renderer, StudioDefaultsShowAFrontalSurfaceNearItsAlbedo) {
  const Lighting studio;
  const glm::vec3 n(0, 0, 1);
  const glm::vec3 shade = studio.ambient + studio.key.colour * std::max(0.0f, glm::dot(n, glm::normalize(studio.key.direction_to_light))) +
                          studio.fill.colour * std::max(0.0f, glm::dot(n, glm::normalize(studio.fill.direction_to_light)));
  EXPECT_NEAR(shade.r, 1.0f, 0.1f);
  EXPECT_GT(studio.key.colour.r, 2.5f * studio.fill.colour.r) << "the key dominates";
  EXPECT_LT(studio.key.direction_to_light.x * studio.fill.direction_to_light.x, 0.0f) << "key and fill from opposite sides";
}

TEST(Renderer, BadLightingIsRefusedWithTheField) {
  Renderer r(2, 2);
  const Mesh q = quad(0, 0, 1, 1);
  DrawItem it = unlit(&q);
  it.shading = Shading::Lambert;
  Lighting bad;
  bad.fill.colour = {0.1f, -1.0f, 0.1f};
  try {
    r.render({it}, Camera::plane(0, 1, 0, 1), glm::vec4(0), bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("fill.colour"), std::string::npos) << e.what();
  }
  bad = Lighting{};
  bad.key.direction_to_light = glm::vec3(0.0f);
  EXPECT_THROW(r.render({it}, Camera::plane(0, 1, 0, 1), glm::vec4(0), bad), Error);
}

}  // namespace
}  // namespace faceover::render

// set_viewport: later renders are that size, drawn through the same camera mapping onto
// it, and a viewport larger than the target is refused.
TEST(Renderer, SetViewportRendersASmallerImage) {
  faceover::render::Renderer r(64, 48);
  faceover::render::Mesh quad;
  quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  quad.indices = {0, 1, 2, 0, 2, 3};
  faceover::render::DrawItem item;
  item.mesh = &quad;
  item.shading = faceover::render::Shading::Unlit;
  const auto cam = faceover::render::Camera::plane(-1, 1, -1, 1);
  EXPECT_EQ(r.render({item}, cam).width_px, 64);
  r.set_viewport(20, 10);
  const auto small = r.render({item}, cam);
  EXPECT_EQ(small.width_px, 20);
  EXPECT_EQ(small.height_px, 10);
  for (size_t i = 3; i < small.pixels.size(); i += 4) EXPECT_FLOAT_EQ(small.pixels[i], 1.0f);
  EXPECT_THROW(r.set_viewport(65, 10), faceover::Error);
}
