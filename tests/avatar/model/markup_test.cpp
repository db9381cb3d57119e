// Mark-up: the 39-FDP subset, JSON round trip, and clear errors for bad mark-ups.
#include "faceover/model/markup.h"

#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "faceover/model/synthetic.h"
#include "faceover/mpeg4/fdp.h"
#include "faceover/support/error.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

Markup good() {
  static const Markup m = photograph(testing::generic_head()).markup;
  return m;
}

std::string error_of(const Markup& m) {
  try {
    validate_markup(m, "test.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Markup, SubsetHas39DistinctFdpsWithThreePerEarAndMirrorsTheRest) {
  const auto& all = conformance_fdps();
  EXPECT_EQ(all.size(), 39u);
  const std::set<std::string> unique(all.begin(), all.end());
  EXPECT_EQ(unique.size(), 39u);
  int left_ear = 0, right_ear = 0;
  for (const auto& id : all) {
    EXPECT_TRUE(mpeg4::find_fdp(id).has_value()) << id;
    const auto& info = mpeg4::fdp(id);
    if (id.rfind("10.", 0) == 0) (info.side == mpeg4::Side::Left ? left_ear : right_ear)++;
    // Every point is marked, or is the mirror of a marked one.
    const auto& side = side_marked_fdps();
    const bool marked = std::find(side.begin(), side.end(), id) != side.end();
    const std::string partner = mpeg4::mirror(info.id).to_string();
    EXPECT_TRUE(marked || std::find(side.begin(), side.end(), partner) != side.end()) << id;
    if (marked) {
      EXPECT_NE(info.side, mpeg4::Side::Left) << id << ": the left is mirrored, not marked";
    }
  }
  EXPECT_EQ(left_ear, 3);
  EXPECT_EQ(right_ear, 3);
  EXPECT_EQ(side_marked_fdps().size(), 24u);
  EXPECT_EQ(front_marked_fdps().size(), 23u);
}

TEST(Markup, JsonRoundTripsAndGoodMarkupValidates) {
  const Markup m = good();
  EXPECT_EQ(error_of(m), "");
  const Markup back = parse_markup(markup_to_json(m), "mem");
  EXPECT_EQ(back.colour_space, m.colour_space);
  EXPECT_EQ(back.front.width_px, m.front.width_px);
  EXPECT_EQ(back.side.height_px, m.side.height_px);
  for (const auto& [id, p] : m.front.points_px) {
    EXPECT_NEAR(back.front.points_px.at(id).x, p.x, 1e-3f);
    EXPECT_NEAR(back.front.points_px.at(id).y, p.y, 1e-3f);
  }
  const auto path = std::filesystem::temp_directory_path() / "faceover_markup_test.json";
  save_markup(path, m);
  EXPECT_EQ(load_markup(path).side.points_px.size(), 24u);
  std::filesystem::remove(path);
}

TEST(Markup, MissingPointIsNamed) {
  Markup m = good();
  m.front.points_px.erase("3.12");
  const std::string e = error_of(m);
  EXPECT_NE(e.find("test.json"), std::string::npos) << e;
  EXPECT_NE(e.find("front photo"), std::string::npos) << e;
  EXPECT_NE(e.find("missing point 3.12"), std::string::npos) << e;
}

TEST(Markup, PointOutsideItsImageIsNamed) {
  Markup m = good();
  m.side.points_px["9.3"].x = static_cast<float>(m.side.width_px) + 5.0f;
  const std::string e = error_of(m);
  EXPECT_NE(e.find("side photo"), std::string::npos) << e;
  EXPECT_NE(e.find("9.3"), std::string::npos) << e;
  EXPECT_NE(e.find("outside"), std::string::npos) << e;
}

TEST(Markup, SidePhotoOfTheWrongSideIsRefused) {
  Markup m = good();
  for (auto& [id, p] : m.side.points_px) p.x = static_cast<float>(m.side.width_px) - p.x;  // a left profile
  const std::string e = error_of(m);
  EXPECT_NE(e.find("side photo"), std::string::npos) << e;
  EXPECT_NE(e.find("left side"), std::string::npos) << e;
}

TEST(Markup, FrontPointsMarkedOnTheFacesLeftAreRefused) {
  Markup m = good();
  for (auto& [id, p] : m.front.points_px) p.x = static_cast<float>(m.front.width_px) - p.x;  // mirrored
  const std::string e = error_of(m);
  EXPECT_NE(e.find("front photo"), std::string::npos) << e;
  EXPECT_NE(e.find("face's left"), std::string::npos) << e;
}

TEST(Markup, LeftSidePointSaysItIsMirrored) {
  Markup m = good();
  m.front.points_px["3.7"] = {10, 10};
  const std::string e = error_of(m);
  EXPECT_NE(e.find("3.7"), std::string::npos) << e;
  EXPECT_NE(e.find("mirrored"), std::string::npos) << e;
  EXPECT_NE(e.find("3.12"), std::string::npos) << e;
}

TEST(Markup, BadJsonAndBadFieldsAreNamed) {
  EXPECT_THROW(parse_markup("{not json", "a.json"), Error);
  try {
    (void)parse_markup(R"({"format":"faceover-markup","version":2})", "b.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos);
  }
  std::string text = markup_to_json(good());
  const auto pos = text.find("\"width_px\"");
  text.replace(pos, 10, "\"widthpx\"");
  try {
    (void)parse_markup(text, "c.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("width_px"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("c.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_markup("/nonexistent/markup.json"), Error);
}

TEST(Markup, UpsideDownPhotoIsRefused) {
  Markup m = good();
  std::swap(m.front.points_px["2.1"], m.front.points_px["11.1"]);
  EXPECT_NE(error_of(m).find("upside down"), std::string::npos);
}

}  // namespace
}  // namespace faceover::model
