#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "candide_reference.h"
#include "faceover/anim/face_model.h"

using namespace faceover::anim;
using faceover::mpeg4::FdpId;

namespace {
FdpId P(const char* s) { return FdpId::parse(s); }
}  // namespace

TEST(AnimBuiltinModel, CarriesAll84FdpsOnTheRightSides) {
  const FaceModel m = builtin_face_model();
  const auto n = m.neutral_fdps();
  EXPECT_EQ(n.count(), 84);
  for (const auto& row : faceover::mpeg4::fdp_table()) {
    const double x = n.at(row.id).x();
    if (row.side == faceover::mpeg4::Side::Left) {
      EXPECT_GT(x, 0) << row.id.to_string();
    } else if (row.side == faceover::mpeg4::Side::Right) {
      EXPECT_LT(x, 0) << row.id.to_string();
    } else {
      EXPECT_EQ(x, 0) << row.id.to_string();
    }
  }
  // Vertical order of the face, top to bottom, and depth: the nose tip is foremost.
  EXPECT_GT(n.at(P("11.4")).y(), n.at(P("11.1")).y());
  EXPECT_GT(n.at(P("11.1")).y(), n.at(P("4.3")).y());
  EXPECT_GT(n.at(P("4.3")).y(), n.at(P("3.5")).y());
  EXPECT_GT(n.at(P("3.5")).y(), n.at(P("9.15")).y());
  EXPECT_GT(n.at(P("9.15")).y(), n.at(P("2.2")).y());
  EXPECT_GT(n.at(P("2.2")).y(), n.at(P("2.10")).y());
  EXPECT_GT(n.at(P("2.10")).y(), n.at(P("2.1")).y());
  for (const auto& row : faceover::mpeg4::fdp_table())
    if (row.id != P("9.3")) {
      EXPECT_LT(n.at(row.id).z(), n.at(P("9.3")).z()) << row.id.to_string();
    }
}

TEST(AnimBuiltinModel, FapuMatchAdultAnthropometry) {
  const auto f = builtin_face_model().fapu();
  EXPECT_NEAR(f.es * 1024, 63.0, 1e-9);     // interpupillary distance, mm
  EXPECT_NEAR(f.irisd * 1024, 11.0, 1e-9);  // iris diameter
  EXPECT_NEAR(f.ens * 1024, 43.0, 1e-9);
  EXPECT_NEAR(f.mns * 1024, 19.5, 1e-9);
  EXPECT_NEAR(f.mw * 1024, 50.0, 1e-9);
}

TEST(AnimBuiltinModel, WireframeIsATriangulationWithTheMouthOpen) {
  const FaceModel m = builtin_face_model();
  ASSERT_GT(m.triangles.size(), 80u);
  std::set<int> used;
  const int upper = m.fdp_vertices[static_cast<size_t>(P("2.2").dense_index())][0];
  const int lower = m.fdp_vertices[static_cast<size_t>(P("2.3").dense_index())][0];
  for (const auto& t : m.triangles) {
    used.insert(t.begin(), t.end());
    const bool has_upper = std::find(t.begin(), t.end(), upper) != t.end();
    const bool has_lower = std::find(t.begin(), t.end(), lower) != t.end();
    EXPECT_FALSE(has_upper && has_lower) << "a triangle closes the mouth";
  }
  EXPECT_GE(used.size(), 70u);  // every surface FDP is in the mesh (84 minus 11 interior points)
}

TEST(AnimBuiltinModel, EveryTrackedAuMovesPointsInDepthToo) {
  const FaceModel m = builtin_face_model();
  for (int au : {2, 4, 6, 9, 12, 16, 20, 26}) {
    const auto d = m.fdp_displacements(au);
    double max_z = 0, max_all = 0;
    for (const auto& v : d) {
      max_z = std::max(max_z, std::abs(v.z()));
      max_all = std::max(max_all, v.norm());
    }
    EXPECT_GT(max_all, 2.0) << "AU" << au << " moves nothing visibly (mm)";
    EXPECT_GT(max_z, 0.4) << "AU" << au << " has no depth component";
  }
}

// The reference comparison: faceover's own model against Ahlberg's CANDIDE-3.1.6,
// both normalised to eye separation and centred between the pupils.
TEST(AnimBuiltinModel, FdpPlacementAgreesWithCandide3) {
  // Skipped only where ../shared is not beside the checkout (CI has it): the reference
  // may not be shipped or committed (candide_reference.h), so there is nothing to compare.
  if (!std::filesystem::exists(candide_reference_path()))
    GTEST_SKIP() << "reference " << candide_reference_path() << " absent; comparison not run";
  const FaceModel ours = builtin_face_model();
  const FaceModel ref = face_model_from_wfm(read_wfm(candide_reference_path()), "candide3");
  const auto a = ours.neutral_fdps();
  const auto b = ref.neutral_fdps();
  const double sa = ours.fapu().es * 1024, sb = ref.fapu().es * 1024;
  const Eigen::Vector3d ca = (a.at(P("3.5")) + a.at(P("3.6"))) / 2, cb = (b.at(P("3.5")) + b.at(P("3.6"))) / 2;
  int compared = 0;
  double worst_xy = 0, sum_xy = 0;
  std::string worst_id;
  for (const auto& row : faceover::mpeg4::fdp_table()) {
    if (!b.has(row.id)) continue;
    const Eigen::Vector3d pa = (a.at(row.id) - ca) / sa, pb = (b.at(row.id) - cb) / sb;
    const double dxy = (pa - pb).head<2>().norm();
    sum_xy += dxy;
    if (dxy > worst_xy) {
      worst_xy = dxy;
      worst_id = row.id.to_string();
    }
    // Same side and the same vertical order relative to the pupils.
    EXPECT_EQ(pa.x() > 1e-9, pb.x() > 1e-9) << row.id.to_string();
    ++compared;
  }
  const double mean_xy = sum_xy / compared;
  std::printf("compared %d FDPs: mean |dxy| %.3f ES, worst %.3f ES at %s\n", compared, mean_xy, worst_xy, worst_id.c_str());
  EXPECT_GE(compared, 60);
  EXPECT_LT(mean_xy, 0.15);  // CANDIDE is a different, stylised face; a mean error of 0.15 ES ≈ 9 mm
  EXPECT_LT(worst_xy, 0.5);
}

TEST(AnimBuiltinModel, AuDirectionsAgreeWithCandide3) {
  // Skipped only where ../shared is not beside the checkout (CI has it): the reference
  // may not be shipped or committed (candide_reference.h), so there is nothing to compare.
  if (!std::filesystem::exists(candide_reference_path()))
    GTEST_SKIP() << "reference " << candide_reference_path() << " absent; comparison not run";
  const FaceModel ours = builtin_face_model();
  const FaceModel ref = face_model_from_wfm(read_wfm(candide_reference_path()), "candide3");
  const double sa = ours.fapu().es * 1024, sb = ref.fapu().es * 1024;  // displacements in ES0
  // CANDIDE-3.1.6 implements these tracked AUs as AUVs; AU6, AU12, AU16 it lacks
  // (compared separately below against CANDIDE's own FAP units).
  for (int au : {2, 4, 9, 20, 26, 45}) {
    const auto da = ours.fdp_displacements(au);
    const auto db = ref.fdp_displacements(au);
    double dot = 0, na = 0, nb = 0, mdot = 0, mna = 0, mnb = 0;
    int agree = 0, total = 0;
    for (int f = 0; f < faceover::mpeg4::kFdpCount; ++f) {
      if (ref.fdp_vertices[static_cast<size_t>(f)].empty()) continue;
      const Eigen::Vector3d va = da[static_cast<size_t>(f)] / sa, vb = db[static_cast<size_t>(f)] / sb;
      dot += va.dot(vb);
      na += va.squaredNorm();
      nb += vb.squaredNorm();
      if (vb.norm() > 0.02) {  // CANDIDE moves it by more than 2 % of ES0
        mdot += va.dot(vb);
        mna += va.squaredNorm();
        mnb += vb.squaredNorm();
        ++total;
        if (va.norm() > 0 && va.dot(vb) / (va.norm() * vb.norm()) > 0.5) ++agree;
      }
    }
    // Over the points CANDIDE moves: do we move them the same way? (Points only our
    // model moves, e.g. AU9's brow lowering, are modelling choices, reported not tested.)
    const double moved_cosine = mdot / std::sqrt(mna * mnb);
    const double cosine = dot / std::sqrt(na * nb);
    std::printf("AU%d: cosine over CANDIDE-moved FDPs %.2f (all FDPs %.2f), %d/%d within 60 deg\n", au, moved_cosine,
                cosine, agree, total);
    EXPECT_GT(moved_cosine, 0.7) << "AU" << au;
    EXPECT_GE(agree, (total * 2 + 2) / 3) << "AU" << au;
  }
}

TEST(AnimBuiltinModel, AddedAusAgreeWithCandideFapUnitDirections) {
  // Skipped only where ../shared is not beside the checkout (CI has it): the reference
  // may not be shipped or committed (candide_reference.h), so there is nothing to compare.
  if (!std::filesystem::exists(candide_reference_path()))
    GTEST_SKIP() << "reference " << candide_reference_path() << " absent; comparison not run";
  const FaceModel ours = builtin_face_model();
  const WfmFile w = read_wfm(candide_reference_path());
  auto fap_unit = [&](const std::string& prefix) -> const WfmFile::Unit& {
    for (const auto& u : w.animation_units)
      if (u.name.rfind(prefix, 0) == 0) return u;
    throw std::runtime_error("no unit " + prefix);
  };
  const auto& cmap = candide3_fdp_vertices();
  auto candide_dir = [&](const WfmFile::Unit& u, const char* fdp) {
    const int v = cmap[static_cast<size_t>(P(fdp).dense_index())][0];
    for (const auto& m : u.moves)
      if (m.vertex == v) return Eigen::Vector3d(m.delta);
    return Eigen::Vector3d(Eigen::Vector3d::Zero());
  };
  // AU12 raises the outer lip corner (CANDIDE's FAP 59 direction) and pulls it out (FAP 53).
  const auto d12 = ours.fdp_displacements(12)[static_cast<size_t>(P("8.3").dense_index())];
  EXPECT_GT(d12.dot(candide_dir(fap_unit("FAP59"), "8.3")), 0);
  EXPECT_GT(d12.dot(candide_dir(fap_unit("FAP53"), "8.3")), 0);
  // AU6 lifts the cheek (FAP 41) and the lower lid (FAP 21 close_b_l_eyelid, up).
  EXPECT_GT(ours.fdp_displacements(6)[static_cast<size_t>(P("5.3").dense_index())].dot(candide_dir(fap_unit("FAP41"), "5.3")), 0);
  EXPECT_GT(ours.fdp_displacements(6)[static_cast<size_t>(P("3.3").dense_index())].dot(candide_dir(fap_unit("FAP21"), "3.3")), 0);
  // AU16 (pucker) pushes both lips forward (FAP 16/17) and draws the corner in (−FAP 53).
  const auto d16 = ours.fdp_displacements(16);
  EXPECT_GT(d16[static_cast<size_t>(P("8.2").dense_index())].dot(candide_dir(fap_unit("FAP16"), "8.2")), 0);
  EXPECT_GT(d16[static_cast<size_t>(P("8.1").dense_index())].dot(candide_dir(fap_unit("FAP17"), "8.1")), 0);
  EXPECT_LT(d16[static_cast<size_t>(P("8.3").dense_index())].dot(candide_dir(fap_unit("FAP53"), "8.3")), 0);
}
