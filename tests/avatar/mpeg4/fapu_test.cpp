#include "faceover/mpeg4/fapu.h"

#include <gtest/gtest.h>

#include "faceover/support/error.h"

using namespace faceover::mpeg4;

namespace {
FdpId P(const char* s) { return FdpId::parse(s); }

FdpPositions synthetic_face() {
  // Millimetres; pupils 64 apart, iris 11, pupil-to-nose 42, nose-to-lip 20, mouth 50.
  FdpPositions n;
  n.set(P("3.5"), {32, 0, 0});
  n.set(P("3.6"), {-32, 0, 0});
  n.set(P("3.1"), {32, 5.5, 1});
  n.set(P("3.3"), {32, -5.5, 1});
  n.set(P("9.15"), {0, -42, 14});
  n.set(P("2.2"), {0, -62, 10});
  n.set(P("8.3"), {25, -63, -4});
  n.set(P("8.4"), {-25, -63, -4});
  return n;
}
}  // namespace

TEST(Mpeg4Fapu, MeasuredOnNeutralFaceDividedBy1024) {
  const Fapu f = fapu_from_neutral(synthetic_face());
  EXPECT_DOUBLE_EQ(f.es, 64.0 / 1024);
  EXPECT_DOUBLE_EQ(f.irisd, 11.0 / 1024);
  EXPECT_DOUBLE_EQ(f.ens, 42.0 / 1024);
  EXPECT_DOUBLE_EQ(f.mns, 20.0 / 1024);
  EXPECT_DOUBLE_EQ(f.mw, 50.0 / 1024);
  EXPECT_DOUBLE_EQ(f.unit(FapUnit::AU), 1e-5);
  EXPECT_TRUE(f.valid());
  const auto a = f.as_array();
  EXPECT_FLOAT_EQ(a[0], 64.0f / 1024);
  EXPECT_FLOAT_EQ(a[4], 50.0f / 1024);
  EXPECT_THROW((void)f.unit(FapUnit::None), faceover::Error);
}

TEST(Mpeg4Fapu, FallsBackToRightEyeAndInnerCorners) {
  FdpPositions n;
  n.set(P("3.5"), {32, 0, 0});
  n.set(P("3.6"), {-32, 0, 0});
  n.set(P("3.2"), {-32, 6, 1});
  n.set(P("3.4"), {-32, -6, 1});
  n.set(P("9.15"), {0, -42, 14});
  n.set(P("2.2"), {0, -62, 10});
  n.set(P("2.4"), {22, -63, -2});
  n.set(P("2.5"), {-22, -63, -2});
  const Fapu f = fapu_from_neutral(n);
  EXPECT_DOUBLE_EQ(f.irisd, 12.0 / 1024);
  EXPECT_DOUBLE_EQ(f.mw, 44.0 / 1024);
}

TEST(Mpeg4Fapu, MissingOrDegeneratePointIsNamed) {
  FdpPositions n = synthetic_face();
  FdpPositions m;
  for (const char* id : {"3.5", "3.6", "3.1", "3.3", "2.2", "8.3", "8.4"}) m.set(P(id), n.at(P(id)));
  try {
    (void)fapu_from_neutral(m);
    FAIL();
  } catch (const faceover::Error& e) {
    EXPECT_NE(std::string(e.what()).find("9.15"), std::string::npos) << e.what();
  }
  n.set(P("2.2"), {0, -42, 10});  // lip at nose height: MNS0 = 0
  try {
    (void)fapu_from_neutral(n);
    FAIL();
  } catch (const faceover::Error& e) {
    EXPECT_NE(std::string(e.what()).find("MNS0"), std::string::npos) << e.what();
  }
}

TEST(Mpeg4Fapu, ExtendedUnitFollowsTheStandardFap) {
  EXPECT_EQ(extended_unit(P("8.3"), Axis::X), FapUnit::MW);   // FAP 53
  EXPECT_EQ(extended_unit(P("8.3"), Axis::Z), FapUnit::MW);   // no FAP: same point's unit
  EXPECT_EQ(extended_unit(P("2.1"), Axis::X), FapUnit::MW);   // FAP 15
  EXPECT_EQ(extended_unit(P("2.1"), Axis::Y), FapUnit::MNS);  // FAP 3
  EXPECT_EQ(extended_unit(P("3.13"), Axis::Y), FapUnit::IRISD);
  EXPECT_EQ(extended_unit(P("11.4"), Axis::Y), FapUnit::ENS);
  EXPECT_EQ(extended_unit(P("9.10"), Axis::Y), FapUnit::MNS);
}
