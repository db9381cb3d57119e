// The round trip of the whole chain (paper §2): deform the generic head by a known
// field, photograph it from the front and the side with known orthographic
// projections, mark the FDPs from their known projections, rebuild from the generic
// head and compare the rebuilt mesh with the deformed one.
#include "faceover/model/build.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "faceover/model/package.h"
#include "faceover/model/synthetic.h"
#include "faceover/support/error.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

// Best uniform scale + translation from a onto b (least squares), as the modeller
// cannot know the absolute size of the photographed head.
struct Sim {
  float s;
  glm::vec3 t;
};
Sim fit(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  glm::dvec3 ma(0), mb(0);
  for (size_t i = 0; i < a.size(); ++i) {
    ma += glm::dvec3(a[i]);
    mb += glm::dvec3(b[i]);
  }
  ma /= static_cast<double>(a.size());
  mb /= static_cast<double>(a.size());
  double num = 0, den = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    num += glm::dot(glm::dvec3(a[i]) - ma, glm::dvec3(b[i]) - mb);
    den += glm::dot(glm::dvec3(a[i]) - ma, glm::dvec3(a[i]) - ma);
  }
  const double s = num / den;
  return {static_cast<float>(s), glm::vec3(mb - s * ma)};
}

struct Err {
  double rms_mm, max_mm;
};
Err compare(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  const Sim sim = fit(a, b);
  double ss = 0, mx = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double e = glm::length(sim.s * a[i] + sim.t - b[i]) * 1000.0;
    ss += e * e;
    mx = std::max(mx, e);
  }
  return {std::sqrt(ss / static_cast<double>(a.size())), mx};
}

TEST(BuildAvatar, RoundTripRebuildsTheDeformedHead) {
  const Head& generic = testing::generic_head();
  const Head truth = testing::deformed_head();
  const SyntheticPhotos photos = photograph(truth);
  std::vector<std::string> lines;
  const BuiltAvatar built = build_avatar(generic, photos.markup, photos.front, photos.side, {},
                                         [&](const std::string& l) { lines.push_back(l); });
  EXPECT_GE(lines.size(), 3u);

  const auto& rebuilt = built.head.part(Part::Skin).mesh.positions;
  const auto& want = truth.part(Part::Skin).mesh.positions;
  const auto& start = generic.part(Part::Skin).mesh.positions;
  ASSERT_EQ(rebuilt.size(), want.size());
  // Face and head only (above the neck, where the FDPs constrain the shape).
  std::vector<glm::vec3> r, w, g;
  for (size_t v = 0; v < want.size(); ++v)
    if (start[v].y > -0.125f) {
      r.push_back(rebuilt[v]);
      w.push_back(want[v]);
      g.push_back(start[v]);
    }
  const Err before = compare(g, w), after = compare(r, w);
  std::printf("round trip: generic vs truth rms %.2f mm max %.2f mm; rebuilt vs truth rms %.2f mm max %.2f mm\n",
              before.rms_mm, before.max_mm, after.rms_mm, after.max_mm);
  // The stated bounds (docs/modelling.md): with 39 FDPs the rebuilt head is within
  // 2 mm RMS and 6 mm worst case of the truth (measured 1.6 / 4.9 mm), and at most
  // 0.4 of the generic head's distance from it (measured 0.31).
  EXPECT_LT(after.rms_mm, 2.0);
  EXPECT_LT(after.max_mm, 6.0);
  EXPECT_LT(after.rms_mm, 0.4 * before.rms_mm);

  // The 39 FDPs themselves land on the truth's (up to the global similarity).
  std::vector<glm::vec3> fr, fw;
  for (const auto& id : conformance_fdps()) {
    fr.push_back(built.head.fdps.at(id).position);
    fw.push_back(truth.fdps.at(id).position);
  }
  const Err fdp = compare(fr, fw);
  EXPECT_LT(fdp.max_mm, 0.5) << "rms " << fdp.rms_mm;
}

TEST(BuildAvatar, PhotoSizeMustMatchTheMarkup) {
  const Head& generic = testing::generic_head();
  SyntheticPhotos photos = photograph(generic);
  photos.markup.front.width_px += 10;
  try {
    (void)build_avatar(generic, photos.markup, photos.front, photos.side);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("front photo"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace faceover::model
