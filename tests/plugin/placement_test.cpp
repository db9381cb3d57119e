// Placement arithmetic: the head lands where the parameters say, at the size they say,
// in any frame size and pixel aspect, and rotates with MPEG-4's signs.
#include "placement.h"

#include "faceover/support/error.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace faceover::plugin;

namespace {

// A stand-in head: the FDPs placement reads, and a cloud of vertices round them.
faceover::model::Head test_head() {
  faceover::model::Head h;
  auto put = [&](const char* id, glm::vec3 p) { h.fdps[id].position = p; };
  put("7.1", {0.0f, -0.08f, -0.02f});
  put("2.1", {0.0f, -0.12f, 0.08f});
  put("11.4", {0.0f, 0.12f, 0.0f});
  put("3.5", {0.032f, 0.0f, 0.09f});
  put("3.6", {-0.032f, 0.0f, 0.09f});
  faceover::model::HeadPart skin;
  for (int i = 0; i < 200; ++i) {
    const float t = static_cast<float>(i) * 0.37f;
    skin.mesh.positions.push_back({0.09f * std::sin(t), -0.25f + 0.37f * (i / 200.0f), 0.1f * std::cos(1.3f * t)});
  }
  h.parts.push_back(skin);
  return h;
}

glm::dvec2 to_pixel(const Framing& f, glm::vec3 p, const glm::mat4& model = glm::mat4(1.0f)) {
  const glm::vec4 clip = f.camera.projection * f.camera.view * model * glm::vec4(p, 1.0f);
  const double nx = clip.x / clip.w, ny = clip.y / clip.w;
  return {f.box.x + (nx + 1) * 0.5 * f.box.width, f.box.y + (1 - ny) * 0.5 * f.box.height};
}

}  // namespace

// The meshes of every part of `head`, as covered_rect takes them.
std::vector<const faceover::render::Mesh*> part_meshes(const faceover::model::Head& head) {
  std::vector<const faceover::render::Mesh*> meshes;
  for (const faceover::model::HeadPart& part : head.parts) meshes.push_back(&part.mesh);
  return meshes;
}

TEST(Placement, MeasuresTheHead) {
  const HeadGeometry g = measure_head(test_head());
  EXPECT_FLOAT_EQ(g.height_m, 0.24f);
  EXPECT_NEAR(g.eye_separation_m, 0.064f, 1e-6);
  EXPECT_GT(g.radius_m, 0.15f);
  faceover::model::Head no_chin = test_head();
  no_chin.fdps.erase("2.1");
  EXPECT_THROW(measure_head(no_chin), faceover::Error);
}

TEST(Placement, TheHeadLandsAtItsPositionAndSize) {
  const HeadGeometry g = measure_head(test_head());
  for (const FrameFormat frame : {FrameFormat{1920, 1080, 1.0}, FrameFormat{1280, 720, 1.0}, FrameFormat{333, 517, 1.0}}) {
    Placement pl;
    pl.x = 0.3137;
    pl.y = 0.618;
    pl.head_height = 0.35;
    const Framing f = frame_head(g, pl, frame);
    const glm::dvec2 centre = to_pixel(f, g.centre);
    EXPECT_NEAR(centre.x, pl.x * frame.width_px, 1e-3) << "sub-pixel placement";
    EXPECT_NEAR(centre.y, pl.y * frame.height_px, 1e-3);
    const double chin_to_crown = to_pixel(f, {0, -0.12f, g.centre.z}).y - to_pixel(f, {0, 0.12f, g.centre.z}).y;
    EXPECT_NEAR(chin_to_crown, pl.head_height * frame.height_px, 1e-3 * frame.height_px);
  }
}

TEST(Placement, EveryRotationStaysInsideTheBox) {
  const faceover::model::Head head = test_head();
  const HeadGeometry g = measure_head(head);
  const Framing f = frame_head(g, Placement{}, FrameFormat{1280, 720, 1.0});
  for (double a : {-1.5, -0.7, 0.0, 0.4, 1.2})
    for (int axis = 0; axis < 3; ++axis) {
      const glm::mat4 m = head_rotation(g, 0, 0, 0, axis == 0 ? a : 0, axis == 1 ? a : 0, axis == 2 ? a : 2 * a);
      for (const glm::vec3& p : head.parts[0].mesh.positions) {
        const glm::dvec2 px = to_pixel(f, p, m);
        ASSERT_GE(px.x, f.box.x);
        ASSERT_LE(px.x, f.box.x + f.box.width);
        ASSERT_GE(px.y, f.box.y);
        ASSERT_LE(px.y, f.box.y + f.box.height);
      }
    }
}

TEST(Placement, HonoursThePixelAspect) {
  const HeadGeometry g = measure_head(test_head());
  const Framing square = frame_head(g, Placement{}, FrameFormat{1920, 1080, 1.0});
  const Framing wide = frame_head(g, Placement{}, FrameFormat{1440, 1080, 4.0 / 3.0});  // HDV anamorphic
  EXPECT_EQ(square.box.height, wide.box.height);
  EXPECT_NEAR(wide.box.width, (square.box.width - 2) * 0.75 + 2, 1.0);
  // The eyes are as far apart physically: in pixels, 3/4 of the square-pixel distance.
  const double es_square = to_pixel(square, {0.032f, 0, 0.09f}).x - to_pixel(square, {-0.032f, 0, 0.09f}).x;
  const double es_wide = to_pixel(wide, {0.032f, 0, 0.09f}).x - to_pixel(wide, {-0.032f, 0, 0.09f}).x;
  EXPECT_NEAR(es_wide / es_square, 0.75, 1e-4);
  EXPECT_NEAR(to_pixel(wide, g.centre).x, 720.0, 1e-3);
}

TEST(Placement, FollowMovesTheHeadByEyeSeparations) {
  const HeadGeometry g = measure_head(test_head());
  Placement pl;
  const Framing still = frame_head(g, pl, FrameFormat{1280, 720, 1.0});
  pl.offset_es = glm::vec2(1.0f, -0.5f);
  const Framing moved = frame_head(g, pl, FrameFormat{1280, 720, 1.0});
  const double es_px = to_pixel(still, {0.032f, 0, g.centre.z}).x - to_pixel(still, {-0.032f, 0, g.centre.z}).x;
  EXPECT_NEAR(to_pixel(moved, g.centre).x - to_pixel(still, g.centre).x, es_px, 1e-2);
  EXPECT_NEAR(to_pixel(moved, g.centre).y - to_pixel(still, g.centre).y, -0.5 * es_px, 1e-2);
  EXPECT_EQ(moved.box.size(), still.box.size()) << "moving never resizes the render target";
}

TEST(Placement, HeadRotationUsesMpeg4Signs) {
  const HeadGeometry g = measure_head(test_head());
  const glm::vec4 nose(g.pivot + glm::vec3(0, 0, 0.1f), 1.0f), top(g.pivot + glm::vec3(0, 0.1f, 0), 1.0f);
  const float ten_deg_au = static_cast<float>(glm::radians(10.0) * 1e5);
  EXPECT_LT((head_rotation(g, ten_deg_au, 0, 0, 0, 0, 0) * nose).y, g.pivot.y - 0.01f) << "48 pitches down";
  EXPECT_GT((head_rotation(g, 0, ten_deg_au, 0, 0, 0, 0) * nose).x, 0.01f) << "49 yaws to the face's left (+x)";
  EXPECT_LT((head_rotation(g, 0, 0, ten_deg_au, 0, 0, 0) * top).x, -0.01f) << "50 rolls to the face's right (-x)";
  // The extra rotation adds to the tracked one.
  const glm::vec4 a = head_rotation(g, ten_deg_au, 0, 0, 0, 0, 0) * nose;
  const glm::vec4 b = head_rotation(g, 0, 0, 0, glm::radians(10.0), 0, 0) * nose;
  EXPECT_NEAR(glm::length(glm::vec3(a - b)), 0.0f, 1e-6);
  // The pivot itself never moves.
  EXPECT_NEAR(glm::length(glm::vec3(head_rotation(g, 5000, -7000, 3000, 0.2, 0.1, 0.3) * glm::vec4(g.pivot, 1)) - g.pivot),
              0.0f, 1e-6);
}

TEST(Placement, StudioLightDirections) {
  const StudioLight l = studio_light(1.5, 90, 0, 0.4, 0.1);
  EXPECT_NEAR(l.key_direction.x, -1.0f, 1e-6) << "positive azimuth: from the frame's left";
  EXPECT_NEAR(l.fill_direction.x, 1.0f, 1e-6) << "the fill from the other side";
  const StudioLight up = studio_light(1, 0, 90, 0.3, 0.1);
  EXPECT_NEAR(up.key_direction.y, 1.0f, 1e-6);
  EXPECT_NEAR(glm::length(studio_light(1, 35, 30, 0.3, 0.1).fill_direction), 1.0f, 1e-6);
  EXPECT_FLOAT_EQ(l.key_intensity, 1.5f);
  EXPECT_FLOAT_EQ(l.ambient, 0.1f);
}

TEST(Placement, TheCoveredRectHoldsEveryVertexAndTheCropRendersItPixelForPixel) {
  const faceover::model::Head head = test_head();
  const HeadGeometry g = measure_head(head);
  const FrameFormat frame{1280, 720, 1.0};
  Placement pl;
  pl.x = 0.98;  // half out of the frame on the right
  const Framing f = frame_head(g, pl, frame);
  const glm::mat4 m = head_rotation(g, 0, 20000, 0, 0, 0, 0);
  const cv::Rect r = covered_rect(part_meshes(head), f, m, frame, 2);
  ASSERT_FALSE(r.empty());
  EXPECT_LE(r.x + r.width, 1280) << "clipped to the frame";
  EXPECT_LT(r.area(), f.box.area() * 0.8) << "tighter than the box";
  const Framing c = crop(f, r);
  for (const glm::vec3& p : head.parts[0].mesh.positions) {
    const glm::dvec2 a = to_pixel(f, p, m), b = to_pixel(c, p, m);
    EXPECT_NEAR(a.x, b.x, 1e-2);  // the same pixel in the frame either way
    EXPECT_NEAR(a.y, b.y, 1e-2);
    if (a.x < 1280) {
      EXPECT_GE(a.x, r.x);
      EXPECT_LE(a.y, r.y + r.height);
      EXPECT_GE(a.y, r.y);
    }
  }
  pl.x = 3.0;  // entirely off screen
  EXPECT_TRUE(covered_rect(part_meshes(head), frame_head(g, pl, frame), m, frame).empty());
}
