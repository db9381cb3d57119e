// RBF conformance (paper §2.2): exact at every FDP, bounded and smooth between,
// neck ring fixed, eyeballs and teeth rigid.
#include "faceover/model/conform.h"

#include <random>

#include <gtest/gtest.h>

#include "faceover/model/markup.h"
#include "faceover/support/error.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

// Targets: the generic FDPs displaced by the known field plus up to a millimetre of
// left-right symmetric noise (what a real mark-up looks like after scaling).
std::map<std::string, glm::vec3> targets() {
  const Head& g = testing::generic_head();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.001f, 0.001f);
  std::map<std::string, glm::vec3> t;
  for (const auto& id : conformance_fdps()) {
    const glm::vec3 p = g.fdps.at(id).position;
    t[id] = p + testing::known_field(p) + glm::vec3(u(rng), u(rng), u(rng));
  }
  return t;
}

TEST(Conform, EveryFdpLandsExactlyOnItsTarget) {
  for (RbfKernel k : {RbfKernel::Triharmonic, RbfKernel::Biharmonic}) {
    RbfOptions o;
    o.kernel = k;
    const auto t = targets();
    const Conformed c = conform(testing::generic_head(), t, o);
    for (const auto& [id, target] : t) EXPECT_LT(glm::distance(c.head.fdps.at(id).position, target), 2e-6f) << id;
  }
}

TEST(Conform, NeckRingStaysFixedAndTheNeckCutBarelyMoves) {
  const Head& g = testing::generic_head();
  const Conformed c = conform(g, targets());
  for (const auto& p : g.neck_ring) EXPECT_LT(glm::length(c.field.displacement(p)), 1e-6f);
  float max_fdp = 0;
  for (const auto& [id, target] : targets()) max_fdp = std::max(max_fdp, glm::distance(target, g.fdps.at(id).position));
  const auto& a = g.part(Part::Skin).mesh.positions;
  const auto& b = c.head.part(Part::Skin).mesh.positions;
  float max_cut = 0;
  for (size_t v = 0; v < a.size(); ++v)
    if (a[v].y < g.y_min + 0.001f) max_cut = std::max(max_cut, glm::distance(a[v], b[v]));
  EXPECT_LT(max_cut, 0.15f * max_fdp) << "neck cut moved " << max_cut << " m";
}

TEST(Conform, DisplacementBetweenFdpsIsBoundedAndSmooth) {
  const Head& g = testing::generic_head();
  const Conformed c = conform(g, targets());
  const auto& m0 = g.part(Part::Skin).mesh;
  const auto& m1 = c.head.part(Part::Skin).mesh;
  float max_fdp = 0;
  for (const auto& [id, target] : targets()) max_fdp = std::max(max_fdp, glm::distance(target, g.fdps.at(id).position));
  float max_any = 0;
  for (size_t v = 0; v < m0.positions.size(); ++v)
    max_any = std::max(max_any, glm::distance(m0.positions[v], m1.positions[v]));
  EXPECT_LT(max_any, 1.5f * max_fdp) << "no overshoot beyond 1.5x the largest FDP move";
  // Smooth: along every edge the displacement changes by less than 0.75 of the edge
  // length (measured 0.53, at the mouth line where 2.2, 8.1 and 8.2 crowd), and no
  // triangle turns over.
  float worst = 0, wl = 0;
  glm::vec3 wp(0);
  int flipped = 0;
  for (size_t t = 0; t < m0.indices.size(); t += 3) {
    const uint32_t i[3] = {m0.indices[t], m0.indices[t + 1], m0.indices[t + 2]};
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = i[e], b = i[(e + 1) % 3];
      const float len = glm::distance(m0.positions[a], m0.positions[b]);
      if (len < 1e-5f) continue;
      const glm::vec3 da = m1.positions[a] - m0.positions[a], db = m1.positions[b] - m0.positions[b];
      if (glm::distance(da, db) / len > worst) { worst = glm::distance(da, db) / len; wp = m0.positions[a]; wl = len; }
    }
    const glm::vec3 n0 = glm::cross(m0.positions[i[1]] - m0.positions[i[0]], m0.positions[i[2]] - m0.positions[i[0]]);
    const glm::vec3 n1 = glm::cross(m1.positions[i[1]] - m1.positions[i[0]], m1.positions[i[2]] - m1.positions[i[0]]);
    if (glm::length(n0) > 1e-10f && glm::dot(n0, n1) <= 0) ++flipped;
  }
  EXPECT_LT(worst, 0.75f) << "at " << wp.x << " " << wp.y << " " << wp.z << " len " << wl;
  EXPECT_EQ(flipped, 0);
}

TEST(Conform, EyeballsAndTeethMoveRigidly) {
  const Head& g = testing::generic_head();
  const auto t = targets();
  const Conformed c = conform(g, t);
  for (Part p : {Part::LeftEye, Part::RightEye, Part::UpperTeeth, Part::LowerTeeth, Part::Tongue, Part::MouthCavity}) {
    const auto& a = g.part(p).mesh.positions;
    const auto& b = c.head.part(p).mesh.positions;
    const glm::vec3 shift = b[0] - a[0];
    for (size_t v = 0; v < a.size(); ++v) EXPECT_LT(glm::distance(b[v] - a[v], shift), 1e-6f) << part_name(p);
  }
  EXPECT_LT(glm::distance(c.head.fdps.at("3.5").position, t.at("3.5")), 2e-6f);
  EXPECT_LT(glm::distance(c.head.fdps.at("3.6").position, t.at("3.6")), 2e-6f);
}

TEST(Conform, RegularisationTradesExactnessAndBadInputsFail) {
  RbfOptions o;
  o.regularisation = 1e-3;
  const auto t = targets();
  const Conformed c = conform(testing::generic_head(), t, o);
  float worst = 0;
  for (const auto& [id, target] : t) worst = std::max(worst, glm::distance(c.head.fdps.at(id).position, target));
  EXPECT_GT(worst, 1e-5f);
  std::vector<glm::vec3> centres = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
  EXPECT_THROW(RbfField::fit(centres, std::vector<glm::vec3>(5), {}), Error);
  EXPECT_THROW(RbfField::fit(centres, std::vector<glm::vec3>(4), {}), Error);
  EXPECT_THROW(conform(testing::generic_head(), {{"99.1", glm::vec3(0)}}), Error);
}

TEST(Conform, AffineFieldIsReproducedEverywhere) {
  // With the affine term, a pure scale of the targets scales the whole head.
  std::vector<glm::vec3> centres, disp;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  for (int i = 0; i < 30; ++i) {
    centres.push_back({u(rng), u(rng), u(rng)});
    disp.push_back(0.1f * centres.back() + glm::vec3(0.01f, -0.02f, 0.0f));
  }
  const RbfField f = RbfField::fit(centres, disp);
  for (int i = 0; i < 20; ++i) {
    const glm::vec3 p(u(rng), u(rng), u(rng));
    EXPECT_LT(glm::distance(f.displacement(p), 0.1f * p + glm::vec3(0.01f, -0.02f, 0.0f)), 1e-5f);
  }
}

}  // namespace
}  // namespace faceover::model
