#include "faceover/mpeg4/fap.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "faceover/support/error.h"

using namespace faceover::mpeg4;

TEST(Mpeg4Fap, SixtyEightUniqueNamesInOrder) {
  std::set<std::string_view> names;
  for (const FapInfo& f : fap_table()) names.insert(f.name);
  EXPECT_EQ(names.size(), 68u);
  EXPECT_EQ(fap(1).name, "viseme");
  EXPECT_EQ(fap(68).name, "pull_r_ear");
  EXPECT_EQ(find_fap("open_jaw"), 3);
  EXPECT_EQ(find_fap("stretch_l_nose"), 61);
  EXPECT_FALSE(find_fap("strecth_l_nose").has_value());
  EXPECT_THROW((void)fap(0), faceover::Error);
  EXPECT_THROW((void)fap(69), faceover::Error);
}

TEST(Mpeg4Fap, KnownRowsOfTableC1) {
  const FapInfo& jaw = fap(3);
  EXPECT_EQ(jaw.unit, FapUnit::MNS);
  EXPECT_EQ(jaw.directionality, Directionality::Unidirectional);
  EXPECT_EQ(jaw.positive, Direction::Down);
  EXPECT_EQ(jaw.fdp, FdpId::parse("2.1"));
  EXPECT_EQ(jaw.translation(), (std::pair{Axis::Y, -1}));
  EXPECT_EQ(fap(19).unit, FapUnit::IRISD);  // Xface scales it by MNS: its bug, not ours
  EXPECT_EQ(fap(15).unit, FapUnit::MW);     // CANDIDE-3 labels it MNS
  EXPECT_EQ(fap(6).translation(), (std::pair{Axis::X, +1}));   // left = +x
  EXPECT_EQ(fap(54).translation(), (std::pair{Axis::X, -1}));  // right = -x
  EXPECT_EQ(fap(16).translation(), (std::pair{Axis::Z, +1}));
  EXPECT_EQ(fap(37).positive, Direction::Right);  // squeeze moves the left brow inwards
  EXPECT_EQ(fap(38).positive, Direction::Left);
  for (int n : {kHeadPitch, kHeadYaw, kHeadRoll}) {
    EXPECT_EQ(fap(n).unit, FapUnit::AU);
    EXPECT_EQ(fap(n).kind, FapKind::Rotation);
    EXPECT_EQ(fap(n).fdp, FdpId::parse("7.1"));
  }
  EXPECT_EQ(fap(47).fdp2, FdpId::parse("6.4"));
  EXPECT_EQ(fap(1).unit, FapUnit::None);
  EXPECT_FALSE(fap(29).translation().has_value());
}

TEST(Mpeg4Fap, FeaturePointSideMatchesNameSide) {
  for (const FapInfo& f : fap_table()) {
    if (!f.fdp) continue;
    const std::string n(f.name);
    const bool l = n.find("_l_") != std::string::npos || n.ends_with("_l");
    const bool r = n.find("_r_") != std::string::npos || n.ends_with("_r");
    if (l) {
      EXPECT_EQ(fdp(*f.fdp).side, Side::Left) << n;
    }
    if (r) {
      EXPECT_EQ(fdp(*f.fdp).side, Side::Right) << n;
    }
    if (f.kind == FapKind::Translation) {
      ASSERT_TRUE(f.translation().has_value()) << n;
    }
  }
}

TEST(Mpeg4Fap, MirroredFapsMoveMirroredPointsInMirroredDirections) {
  // For each _l_/_r_ pair the right one must move the mirror FDP; horizontal
  // directions flip (left<->right), vertical and depth directions are kept.
  int pairs = 0;
  for (const FapInfo& f : fap_table()) {
    std::string n(f.name);
    if (f.kind != FapKind::Translation) continue;
    if (const auto pos = n.find("_l_"); pos != std::string::npos) {
      n.replace(pos, 3, "_r_");
    } else if (const auto lm = n.find("_lm"); lm != std::string::npos) {
      n.replace(lm, 3, "_rm");
    } else {
      continue;
    }
    const auto other = find_fap(n);
    ASSERT_TRUE(other.has_value()) << n;
    const FapInfo& g = fap(*other);
    EXPECT_EQ(mirror(*f.fdp), *g.fdp) << n;
    EXPECT_EQ(f.unit, g.unit) << n;
    const auto tf = *f.translation();
    const auto tg = *g.translation();
    EXPECT_EQ(tf.first, tg.first) << n;
    EXPECT_EQ(tf.second, tf.first == Axis::X ? -tg.second : tg.second) << n;
    ++pairs;
  }
  EXPECT_EQ(pairs, 20);  // 6,8,10,12,19,21,27,31,33,35,37,39,41,53,55,57,59,61,65,67
}

TEST(Mpeg4Fap, FapForFindsTheStandardParameter) {
  EXPECT_EQ(fap_for(FdpId::parse("2.1"), Axis::Y), 3);
  EXPECT_EQ(fap_for(FdpId::parse("2.1"), Axis::Z), 14);
  EXPECT_EQ(fap_for(FdpId::parse("2.1"), Axis::X), 15);
  EXPECT_EQ(fap_for(FdpId::parse("8.3"), Axis::X), 53);
  EXPECT_EQ(fap_for(FdpId::parse("8.3"), Axis::Y), 59);
  EXPECT_FALSE(fap_for(FdpId::parse("8.3"), Axis::Z).has_value());  // paper §3.2.4's example gap
  EXPECT_FALSE(fap_for(FdpId::parse("11.4"), Axis::Y).has_value());
}
