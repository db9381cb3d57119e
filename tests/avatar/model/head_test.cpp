// Head helpers: part names, normals, validation.
#include "faceover/model/head.h"

#include <gtest/gtest.h>

#include "faceover/support/error.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

TEST(Head, PartNamesRoundTripAndUnknownNamesFail) {
  for (Part p : {Part::Skin, Part::LeftEye, Part::RightEye, Part::UpperTeeth, Part::LowerTeeth, Part::Tongue, Part::MouthCavity})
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
