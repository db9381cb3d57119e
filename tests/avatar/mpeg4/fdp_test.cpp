#include "faceover/mpeg4/fdp.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "faceover/support/error.h"

using namespace faceover::mpeg4;

TEST(Mpeg4Fdp, GroupSizesAddUpTo84InDenseOrder) {
  int total = 0;
  for (int s : kFdpGroupSizes) total += s;
  EXPECT_EQ(total, 84);
  // ISO 14496-2 Annex C group sizes (visage FDP.cpp groupSizes agrees).
  EXPECT_EQ(kFdpGroupSizes[0], 14);   // group 2
  EXPECT_EQ(kFdpGroupSizes[7], 15);   // group 9
  EXPECT_EQ(kFdpGroupSizes[5], 1);    // group 7 (top of spine)
  int k = 0;
  for (const FdpInfo& row : fdp_table()) {
    EXPECT_EQ(row.id.dense_index(), k);
    EXPECT_EQ(FdpId::from_dense_index(k), row.id);
    ++k;
  }
}

TEST(Mpeg4Fdp, LookupByIdString) {
  EXPECT_EQ(fdp("3.7").description, "Left corner of left eye (outer)");
  EXPECT_EQ(fdp("2.1").description, "Bottom of the chin");
  EXPECT_EQ(fdp("11.6").side, Side::Centre);
  EXPECT_EQ(FdpId::parse("9.15").dense_index(), 14 + 14 + 6 + 4 + 4 + 1 + 10 + 14);
  EXPECT_EQ(FdpId::parse("10.10").to_string(), "10.10");
  EXPECT_FALSE(find_fdp("2.15").has_value());
  EXPECT_FALSE(find_fdp("1.1").has_value());
  EXPECT_FALSE(find_fdp("12.1").has_value());
  EXPECT_FALSE(find_fdp("3").has_value());
  EXPECT_FALSE(find_fdp("3.x").has_value());
  EXPECT_FALSE(find_fdp("").has_value());
  EXPECT_FALSE(find_fdp("3.7 ").has_value());
  try {
    (void)fdp("7.2");
    FAIL() << "7.2 accepted";
  } catch (const faceover::Error& e) {
    EXPECT_NE(std::string(e.what()).find("7.2"), std::string::npos);
  }
}

TEST(Mpeg4Fdp, SidesAndMirrorsAreConsistent) {
  for (const FdpInfo& row : fdp_table()) {
    const FdpId m = mirror(row.id);
    EXPECT_EQ(mirror(m), row.id) << row.id.to_string();
    const Side ms = fdp(m).side;
    if (row.side == Side::Centre) {
      EXPECT_EQ(m, row.id) << row.id.to_string();
    } else {
      EXPECT_NE(ms, row.side) << row.id.to_string();
      EXPECT_NE(ms, Side::Centre) << row.id.to_string();
      EXPECT_EQ(m.group, row.id.group);
    }
    // Wording names the side wherever it says left/right of the face.
    const std::string d(row.description);
    if (d.find("left eye") != std::string::npos || d.find("left eyebrow") != std::string::npos) {
      EXPECT_EQ(row.side, Side::Left) << d;
    }
    if (d.find("right eye") != std::string::npos || d.find("right eyebrow") != std::string::npos) {
      EXPECT_EQ(row.side, Side::Right) << d;
    }
  }
  // The mirrored pairs that break the odd = left pattern in the standard.
  EXPECT_EQ(fdp("8.9").side, Side::Right);
  EXPECT_EQ(fdp("8.10").side, Side::Left);
  EXPECT_EQ(fdp("9.4").side, Side::Right);
  EXPECT_EQ(fdp("9.7").side, Side::Left);
  EXPECT_EQ(fdp("11.2").side, Side::Right);
  EXPECT_EQ(mirror(FdpId::parse("3.7")), FdpId::parse("3.12"));
  EXPECT_EQ(mirror(FdpId::parse("3.8")), FdpId::parse("3.11"));
}
