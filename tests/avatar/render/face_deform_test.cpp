// The vertex-shader deformation's own contract: attribute checks, each kind's pose read
// back by transform feedback, and its draw through the renderer. The face's deformation
// against the CPU deformer is tests/avatar/puppet/gpu_deformation_test.cpp.
#include "faceover/render/face_deform.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "faceover/support/error.h"

namespace faceover::render {
namespace {

Mesh triangle() {
  Mesh m;
  m.positions = {{0.0f, 0.0f, 0.0f}, {0.1f, 0.0f, 0.0f}, {0.0f, 0.1f, 0.0f}};
  m.normals.assign(3, glm::vec3(0, 0, 1));
  m.uvs = {{0, 0}, {1, 0}, {0, 1}};
  m.indices = {0, 1, 2};
  return m;
}

DeformAttributes skin_attributes(size_t n) {
  DeformAttributes a;
  a.kind = DeformKind::Skin;
  a.control.assign(n, {});
  a.weight.assign(n, {});
  a.jaw_follow.assign(n, 0.0f);
  a.head_follow.assign(n, 1.0f);
  a.lid.assign(n, glm::vec4(-1, 0, 0, 0));
  a.lid_shape.assign(n, glm::vec4(0.0f));
  a.eye_clamp.assign(n, glm::vec4(-1, 0, 0, 0));
  return a;
}

TEST(DeformAttributes, WrongSizesAndIndicesAreRefusedByName) {
  DeformAttributes a = skin_attributes(3);
  EXPECT_NO_THROW(a.validate("t", 3));
  a.weight.pop_back();
  try {
    a.validate("t", 3);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("weight sets"), std::string::npos) << e.what();
  }
  a = skin_attributes(3);
  a.control[1][0] = kMaxDeformControls;
  EXPECT_THROW(a.validate("t", 3), Error);
  a = skin_attributes(3);
  a.lid[2] = glm::vec4(1, 0, static_cast<float>(kMaxRimSlots), 0);
  EXPECT_THROW(a.validate("t", 3), Error);
  DeformAttributes blend;
  blend.kind = DeformKind::JawBlend;
  EXPECT_THROW(blend.validate("t", 3), Error) << "JawBlend needs its per-vertex weights";
}

TEST(DeformedMesh, SkinIsMovedByItsWeightedControlsAndKeptOutOfTheEyeball) {
  Renderer r(8, 8);
  DeformAttributes a = skin_attributes(3);
  a.control[0] = {0, 1};
  a.weight[0] = {0.25f, 0.75f};
  a.control[1] = {1};
  a.weight[1] = {1.0f};
  a.eye_clamp[2] = glm::vec4(0, 0.05f, 0.08f, 0);  // vertex 2 stays 5 mm (open) .. 8 mm (shut) from eye 0
  DeformedMesh mesh(r, triangle(), a);
  DeformState s;
  s.control_d = {{0.0f, 0.0f, 0.04f}, {0.0f, 0.02f, 0.0f}};
  s.eye_centre[0] = {0.0f, 0.1f, -0.01f};
  s.eye_shut[0] = 0.5f;
  const auto p = mesh.pose_on_gpu(s);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].z, 0.01f, 1e-6f);
  EXPECT_NEAR(p[0].y, 0.015f, 1e-6f);
  EXPECT_NEAR(p[1].y, 0.02f, 1e-6f);
  EXPECT_NEAR(glm::distance(p[2], s.eye_centre[0]), 0.065f, 1e-6f) << "halfway between the open and shut clearance";
}

TEST(DeformedMesh, RigidKindsFollowTheJawTheEyeAndTheHead) {
  Renderer r(8, 8);
  DeformState s;
  s.jaw = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -0.01f, 0.002f));
  s.spine_pivot = {0.0f, -0.1f, 0.0f};
  DeformAttributes jaw;
  jaw.kind = DeformKind::Jaw;
  DeformedMesh on_jaw(r, triangle(), jaw);
  auto p = on_jaw.pose_on_gpu(s);
  EXPECT_NEAR(p[1].x, 0.1f, 1e-6f);
  EXPECT_NEAR(p[1].y, -0.01f, 1e-6f);
  EXPECT_NEAR(p[1].z, 0.002f, 1e-6f);
  // A quarter turn about +y at the pivot: x -> -z.
  s.head = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 1, 0));
  DeformAttributes skull;
  skull.kind = DeformKind::Skull;
  DeformedMesh on_skull(r, triangle(), skull);
  p = on_skull.pose_on_gpu(s);
  EXPECT_NEAR(p[1].x, 0.0f, 1e-6f);
  EXPECT_NEAR(p[1].z, -0.1f, 1e-6f);
  // The skin takes the head rotation's share: half of it at head_follow 0.5.
  DeformAttributes skin = skin_attributes(3);
  skin.head_follow = {0.5f, 0.5f, 0.5f};
  DeformedMesh half(r, triangle(), skin);
  s.control_d = {glm::vec3(0.0f)};
  p = half.pose_on_gpu(s);
  EXPECT_NEAR(p[1].x, 0.1f * std::cos(glm::radians(45.0f)), 1e-6f);
  EXPECT_NEAR(p[1].z, -0.1f * std::sin(glm::radians(45.0f)), 1e-6f);
}

TEST(DeformedMesh, IsDrawnPosedAndNeedsItsState) {
  Renderer r(32, 32);
  DeformAttributes a;
  a.kind = DeformKind::Jaw;
  const Mesh m = triangle();
  DeformedMesh mesh(r, m, a);
  DeformState s;
  DrawItem it;
  it.mesh = &m;
  it.shading = Shading::Unlit;
  it.deformed = &mesh;
  const Camera cam = Camera::plane(-0.1f, 0.1f, -0.1f, 0.1f);
  EXPECT_THROW(r.render({it}, cam), Error) << "no deform state";
  it.deform_state = &s;
  const ImageRGBA still = r.render({it}, cam);
  s.jaw = glm::translate(glm::mat4(1.0f), glm::vec3(-0.1f, -0.1f, 0.0f));  // into the lower-left quarter
  const ImageRGBA moved = r.render({it}, cam);
  // Rows top first: the unmoved triangle covers the top-right quarter's lower-left
  // corner; moved, the image's lower-left quarter.
  EXPECT_GT(still.at(18, 12)[3], 0.5f);
  EXPECT_EQ(moved.at(18, 12)[3], 0.0f);
  EXPECT_GT(moved.at(2, 28)[3], 0.5f);
  EXPECT_EQ(still.at(2, 28)[3], 0.0f);
}

}  // namespace
}  // namespace faceover::render
