// Head helpers: part names, normals, validation.
#include "faceover/model/head.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "faceover/support/error.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

TEST(Head, PartNamesRoundTripAndUnknownNamesFail) {
  for (Part p : {Part::Skin, Part::LeftEye, Part::RightEye, Part::UpperTeeth, Part::LowerTeeth, Part::Tongue, Part::MouthCavity,
                 Part::LeftEyeSocket, Part::RightEyeSocket})
    EXPECT_EQ(part_from_name(part_name(p)), p);
  try {
    (void)part_from_name("nose");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nose"), std::string::npos);
  }
}

TEST(Head, NormalsOfAFlatQuadPointAlongItsWinding) {
  render::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2, 0, 2, 3};
  compute_normals(m);
  for (const auto& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(Head, SeamDuplicatesShareNormalsButLipDuplicatesDoNot) {
  render::Mesh m;
  // Two triangles meeting at a crease along x = 0; the crease vertices duplicated.
  m.positions = {{0, 0, 0}, {0, 1, 0}, {-1, 0, 1}, {0, 0, 0}, {0, 1, 0}, {1, 0, 1}};
  m.indices = {0, 2, 1, 3, 4, 5};
  m.uvs = {{0, 0}, {0, 1}, {0.5f, 0}, {1, 0}, {1, 1}, {0.5f, 0}};  // differing uvs: a seam
  compute_normals(m);
  EXPECT_NEAR(glm::distance(m.normals[0], m.normals[3]), 0.0f, 1e-6f);
  m.uvs = {{0, 0}, {0, 1}, {0.5f, 0}, {0, 0}, {0, 1}, {0.5f, 0}};  // same uvs: kept apart
  compute_normals(m);
  EXPECT_GT(glm::distance(m.normals[0], m.normals[3]), 0.1f);
}

// The per-tick normals: the same as one thread summing triangle by triangle (the
// definition, written out here), bit for bit, on any number of threads; a mesh of
// another shape is refused rather than read out of bounds.
TEST(Head, VertexNormalsEqualTheSerialSumOnAnyThreadCountAndRefuseAnotherMesh) {
  render::Mesh skin = testing::generic_head().part(Part::Skin).mesh;
  for (size_t v = 0; v < skin.positions.size(); ++v)  // not the neutral's normals
    skin.positions[v] += 0.01f * glm::vec3(std::sin(0.7f * v), std::cos(1.3f * v), std::sin(2.1f * v));
  std::vector<glm::vec3> acc(skin.positions.size(), glm::vec3(0.0f));
  for (size_t t = 0; t + 2 < skin.indices.size(); t += 3) {
    const uint32_t a = skin.indices[t], b = skin.indices[t + 1], c = skin.indices[t + 2];
    const glm::vec3 fn = glm::cross(skin.positions[b] - skin.positions[a], skin.positions[c] - skin.positions[a]);
    acc[a] += fn, acc[b] += fn, acc[c] += fn;
  }
  for (const auto& members : texture_seam_groups(skin)) {
    glm::vec3 sum(0.0f);
    for (uint32_t i : members) sum += acc[i];
    for (uint32_t i : members) acc[i] = sum;
  }
  VertexNormals normals(skin, true);
  const int threads = cv::getNumThreads();
  for (int n : {1, 2, 4}) {
    cv::setNumThreads(n);
    render::Mesh m = skin;
    m.normals.clear();
    normals.compute(m);
    ASSERT_EQ(m.normals.size(), acc.size());
    size_t differ = 0;
    for (size_t v = 0; v < acc.size(); ++v) {
      const float l = glm::length(acc[v]);
      differ += m.normals[v] != (l > 0 ? acc[v] / l : glm::vec3(0, 0, 1));
    }
    EXPECT_EQ(differ, 0u) << n << " threads";
  }
  cv::setNumThreads(threads);
  render::Mesh fewer = skin;
  fewer.positions.pop_back();
  EXPECT_THROW(normals.compute(fewer), Error);
  render::Mesh wrong = skin;
  wrong.indices[4] = static_cast<uint32_t>(wrong.positions.size());
  EXPECT_THROW(VertexNormals(wrong, true), Error);
}

TEST(Head, ValidateNamesTheFdpThatPointsNowhere) {
  Head h = testing::generic_head();
  h.fdps["3.7"].vertex = 99999999;
  try {
    h.validate("test head");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("3.7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test head"), std::string::npos) << e.what();
  }
}

TEST(Head, CylinderAngleIsZeroAtTheFrontAndPositiveToTheLeft) {
  EXPECT_FLOAT_EQ(cylinder_angle_rad({0, 0, 1}), 0.0f);
  EXPECT_NEAR(cylinder_angle_rad({1, 0, 0}), 1.5707963f, 1e-6f);
  EXPECT_NEAR(std::abs(cylinder_angle_rad({0, 0, -1})), 3.1415926f, 1e-6f);
}

}  // namespace
}  // namespace faceover::model
