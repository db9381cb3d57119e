// 3-D feature points (paper §2.2): which photo each coordinate comes from, mirroring,
// the one scale for both photos, and the fit onto the generic head.
#include "faceover/model/features.h"

#include <gtest/gtest.h>

#include "faceover/model/synthetic.h"
#include "faceover/mpeg4/fdp.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

TEST(FeaturePoints, PhotosOfTheGenericHeadGiveBackItsFdps) {
  const Head& g = testing::generic_head();
  const FeaturePoints f = feature_points(photograph(g).markup, g);
  ASSERT_EQ(f.head_space.size(), 39u);
  for (const auto& id : conformance_fdps())
    EXPECT_LT(glm::distance(f.head_space.at(id), g.fdps.at(id).position), 2e-4f) << id;
  EXPECT_NEAR(f.projection.k_side_to_front, 2000.0f / 1550.0f, 1e-3f);
  EXPECT_NEAR(f.projection.scale, 1.0f / 2000.0f, 1e-6f);
}

TEST(FeaturePoints, MirroredPointsAreSymmetric) {
  const Head truth = testing::deformed_head();
  const FeaturePoints f = feature_points(photograph(truth).markup, testing::generic_head());
  float x0 = f.photo_space.at("9.3").x;
  for (const auto& id : conformance_fdps()) {
    const auto fid = mpeg4::FdpId::parse(id);
    const std::string partner = mpeg4::mirror(fid).to_string();
    const glm::vec3 a = f.photo_space.at(id), b = f.photo_space.at(partner);
    EXPECT_NEAR(a.x - x0, x0 - b.x, 1e-3f) << id;
    EXPECT_FLOAT_EQ(a.y, b.y) << id;
    EXPECT_FLOAT_EQ(a.z, b.z) << id;
  }
}

TEST(FeaturePoints, FaceTakesXYFromFrontAndZFromSideEarsTakeYZFromSide) {
  const Head& g = testing::generic_head();
  const Markup base = photograph(g).markup;
  const FeaturePoints f0 = feature_points(base, g);
  // Moving a face point on the side photo changes only its z.
  Markup m = base;
  m.side.points_px["3.12"] += glm::vec2(6.0f, 9.0f);
  FeaturePoints f1 = feature_points(m, g);
  glm::vec3 d = f1.photo_space.at("3.12") - f0.photo_space.at("3.12");
  EXPECT_FLOAT_EQ(d.x, 0.0f);
  EXPECT_FLOAT_EQ(d.y, 0.0f);
  EXPECT_NEAR(d.z, 6.0f * f0.projection.k_side_to_front, 1e-3f);
  // Moving an ear point vertically on the front photo changes nothing; on the side
  // photo it moves the ear's y.
  m = base;
  m.front.points_px["10.2"].y += 12.0f;
  f1 = feature_points(m, g);
  EXPECT_EQ(f1.photo_space.at("10.2"), f0.photo_space.at("10.2"));
  m = base;
  m.side.points_px["10.2"].y += 12.0f;
  f1 = feature_points(m, g);
  d = f1.photo_space.at("10.2") - f0.photo_space.at("10.2");
  EXPECT_NEAR(d.y, -12.0f * f0.projection.k_side_to_front, 1e-3f);
  EXPECT_FLOAT_EQ(d.x, 0.0f);
}

TEST(FeaturePoints, SidePhotoScaleDoesNotChangeTheResult) {
  const Head& g = testing::generic_head();
  const Markup base = photograph(g).markup;
  Markup big = base;
  big.side.width_px *= 2;
  big.side.height_px *= 2;
  for (auto& [id, p] : big.side.points_px) p *= 2.0f;
  const FeaturePoints a = feature_points(base, g), b = feature_points(big, g);
  for (const auto& id : conformance_fdps())
    EXPECT_LT(glm::distance(a.head_space.at(id), b.head_space.at(id)), 1e-6f) << id;
  EXPECT_NEAR(b.projection.k_side_to_front, 0.5f * a.projection.k_side_to_front, 1e-5f);
}

TEST(FeaturePoints, ProjectionMapsHeadPointsBackOntoThePhotos) {
  const Head& g = testing::generic_head();
  const PhotoRig rig;
  const Markup m = photograph(g, rig).markup;
  const FeaturePoints f = feature_points(m, g);
  for (const char* id : {"9.3", "3.12", "2.14", "10.4"}) {
    const glm::vec3 p = g.fdps.at(id).position;
    EXPECT_LT(glm::distance(f.projection.side_px(p), rig_side_px(rig, p)), 0.5f) << id;
    EXPECT_LT(glm::distance(f.projection.front_px(p), rig_front_px(rig, p)), 0.5f) << id;
  }
}

}  // namespace
}  // namespace faceover::model
