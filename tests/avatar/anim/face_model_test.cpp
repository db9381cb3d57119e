#include "faceover/anim/face_model.h"

#include <gtest/gtest.h>

#include <string>

#include "candide_reference.h"
#include "faceover/support/error.h"

using namespace faceover::anim;
using faceover::mpeg4::FdpId;

namespace {

// A tiny .wfm in Ahlberg's Appendix D layout, written for this test.
const char* kTiny = R"(# tiny test model
# VERTEX LIST:
4
0 0 0
1 0 0
0 1 0
0 0 1
# FACE LIST:
2
0 1 2
0 2 3
# ANIMATION UNITS LIST:
2

# AUV5 Outer brow raiser (AU2)
1
2 0 0.5 0

# FAP 3 open_jaw
# MNS
2
0 0 -1 0
1 0 -1 0.25

# SHAPE UNITS LIST:
1
# Head height
1
3 0 0.2 0
# ANIMATION PARAMETERS:
0
)";

std::string error_of(const std::string& text) {
  try {
    (void)parse_wfm(text, "bad.wfm");
  } catch (const faceover::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AnimWfm, ParsesVerticesFacesUnitsWithNamesAndFapu) {
  const WfmFile w = parse_wfm(kTiny, "tiny.wfm");
  ASSERT_EQ(w.vertices.size(), 4u);
  EXPECT_EQ(w.vertices[3].z(), 1.0);
  ASSERT_EQ(w.faces.size(), 2u);
  EXPECT_EQ(w.faces[1][2], 3);
  ASSERT_EQ(w.animation_units.size(), 2u);
  EXPECT_EQ(w.animation_units[0].name, "AUV5 Outer brow raiser (AU2)");
  EXPECT_EQ(w.animation_units[0].fapu, "");
  EXPECT_EQ(w.animation_units[1].name, "FAP 3 open_jaw");
  EXPECT_EQ(w.animation_units[1].fapu, "MNS");
  ASSERT_EQ(w.animation_units[1].moves.size(), 2u);
  EXPECT_DOUBLE_EQ(w.animation_units[1].moves[1].delta.z(), 0.25);
  ASSERT_EQ(w.shape_units.size(), 1u);
  EXPECT_EQ(w.shape_units[0].name, "Head height");
}

TEST(AnimWfm, MalformedFilesNameLineAndProblem) {
  std::string t = kTiny;
  EXPECT_NE(error_of(std::string(t).replace(t.find("1 0 0\n"), 6, "1 0\n")).find("bad.wfm:5: expected 'x y z' for vertex 1"),
            std::string::npos)
      << error_of(std::string(t).replace(t.find("1 0 0\n"), 6, "1 0\n"));
  EXPECT_NE(error_of(std::string(t).replace(t.find("0 2 3"), 5, "0 2 9")).find("uses vertex 9 of 4"), std::string::npos);
  EXPECT_NE(error_of(std::string(t).replace(t.find("2 0 0.5 0"), 9, "7 0 0.5 0")).find("moves vertex 7"), std::string::npos);
  EXPECT_NE(error_of(std::string(t).replace(t.find("0 0 -1 0\n"), 9, "0 0 -x 0\n")).find("'-x' is not a number"), std::string::npos);
  EXPECT_NE(error_of("# only a comment\n").find("file ends; expected number of vertices"), std::string::npos);
  EXPECT_NE(error_of("3\n0 0 0\n").find("file ends"), std::string::npos);
  EXPECT_THROW((void)read_wfm("/nonexistent/x.wfm"), faceover::Error);
}

TEST(AnimWfm, SmallModelNeedsAnFdpMap) {
  const WfmFile w = parse_wfm(kTiny, "tiny.wfm");
  try {
    (void)face_model_from_wfm(w, "tiny");
    FAIL();
  } catch (const faceover::Error& e) {
    EXPECT_NE(std::string(e.what()).find("113-vertex"), std::string::npos) << e.what();
  }
}

TEST(AnimWfm, Candide3MapPutsEveryFdpOnItsSide) {
  // Skipped only where ../shared is not beside the checkout (CI has it): the reference
  // may not be shipped or committed (candide_reference.h), so there is nothing to compare.
  if (!std::filesystem::exists(candide_reference_path()))
    GTEST_SKIP() << "reference " << candide_reference_path() << " absent; comparison not run";
  const WfmFile w = read_wfm(candide_reference_path());
  EXPECT_EQ(w.vertices.size(), 113u);
  EXPECT_EQ(w.faces.size(), 184u);
  EXPECT_EQ(w.animation_units.size(), 65u);
  EXPECT_EQ(w.shape_units.size(), 14u);
  const auto& map = candide3_fdp_vertices();
  int mapped = 0;
  for (const auto& row : faceover::mpeg4::fdp_table()) {
    const auto& vs = map[static_cast<size_t>(row.id.dense_index())];
    if (vs.empty()) continue;
    ++mapped;
    double x = 0;
    for (int v : vs) x += w.vertices.at(static_cast<size_t>(v)).x();
    x /= static_cast<double>(vs.size());
    if (row.side == faceover::mpeg4::Side::Left) {
      EXPECT_GT(x, 0) << row.id.to_string();
    } else if (row.side == faceover::mpeg4::Side::Right) {
      EXPECT_LT(x, 0) << row.id.to_string();
    } else {
      EXPECT_NEAR(x, 0, 1e-9) << row.id.to_string();
    }
  }
  EXPECT_EQ(mapped, 67);  // standards.md §1.4: 67 of the 84 FDPs have a CANDIDE-3 vertex
}

TEST(AnimWfm, Candide3LoadsWithItsAusAndTheSynthesisedOnes) {
  // Skipped only where ../shared is not beside the checkout (CI has it): the reference
  // may not be shipped or committed (candide_reference.h), so there is nothing to compare.
  if (!std::filesystem::exists(candide_reference_path()))
    GTEST_SKIP() << "reference " << candide_reference_path() << " absent; comparison not run";
  const FaceModel m = face_model_from_wfm(read_wfm(candide_reference_path()), "candide3");
  // FAPU computed from the file (standards.md §1.2 lists the same numbers).
  const auto f = m.fapu();
  EXPECT_NEAR(f.es * 1024, 0.613, 1e-3);
  EXPECT_NEAR(f.mw * 1024, 0.492, 1e-3);
  EXPECT_NEAR(f.mns * 1024, 0.196, 1e-3);
  EXPECT_NEAR(f.ens * 1024, 0.4225, 1e-3);
  // IRISD0 = 3.1.y - 3.3.y (eyelids, vertices 21/22); Ahlberg's Table 2 measures the iris box (0.085).
  EXPECT_NEAR(f.irisd * 1024, 0.082, 1e-9);
  // AU26 comes from AUV11 (jaw drop): the chin (2.1 = vertex 10) moves (0, -0.13, -0.15).
  const auto d26 = m.fdp_displacements(26)[static_cast<size_t>(FdpId::parse("2.1").dense_index())];
  EXPECT_NEAR(d26.y(), -0.13, 1e-9);
  EXPECT_NEAR(d26.z(), -0.15, 1e-9);
  // AU12 is synthesised from FAP 59 (raise_l_cornerlip_o, +150 MNS units): 8.3 goes up.
  const auto d12 = m.fdp_displacements(12)[static_cast<size_t>(FdpId::parse("8.3").dense_index())];
  EXPECT_GT(d12.y(), 0.02);
  EXPECT_GT(d12.x(), 0.0);  // and out, to the face's left
  EXPECT_LT(m.fdp_displacements(16)[static_cast<size_t>(FdpId::parse("8.3").dense_index())].x(), 0.0);
}
