#include "faceover/anim/track_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "faceover/support/error.h"

using namespace faceover::anim;

namespace {
const std::string kHeader =
    "frame,found,left_eye_x,left_eye_y,right_eye_x,right_eye_y,yaw_deg,pitch_deg,roll_deg,mouth_width,mouth_height,"
    "au2,au4,au6,au9,au12,au16,au20,au26";

std::string error_of(const std::string& text) {
  try {
    (void)parse_track_csv(text, "t.csv", faceover::FrameRate{});
  } catch (const faceover::Error& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(AnimTrackCsv, ReadsRowsWithDegreesAndAus) {
  const std::string text = kHeader + ",score_extra\n0,1,210,140,190,141,10,-5,2.5,0.8,0.1,1,0,0,0,1,0,0,1,42\n" +
                           "2,0,,,,,,,,,,,,,,,,,\n";
  const auto rows = parse_track_csv(text, "t.csv", faceover::FrameRate{});
  ASSERT_EQ(rows.size(), 2u);
  const TrackSample& s = rows[0].sample;
  EXPECT_TRUE(s.found);
  EXPECT_NEAR(s.yaw_rad, 10 * std::numbers::pi / 180, 1e-12);
  EXPECT_NEAR(s.pitch_rad, -5 * std::numbers::pi / 180, 1e-12);
  EXPECT_NEAR(s.roll_rad, 2.5 * std::numbers::pi / 180, 1e-12);
  EXPECT_EQ(s.au[0], 1.0f);   // au2
  EXPECT_EQ(s.au[4], 1.0f);   // au12
  EXPECT_EQ(s.au[7], 1.0f);   // au26
  EXPECT_EQ(s.au[1], 0.0f);
  EXPECT_EQ(rows[1].frame, 2);
  EXPECT_FALSE(rows[1].sample.found);
  EXPECT_EQ(rows[1].sample.source_sequence, 2u);
  EXPECT_EQ(rows[1].sample.source_timestamp_ns, 80'000'000u);
}

TEST(AnimTrackCsv, BadInputNamesLineAndColumn) {
  EXPECT_NE(error_of("frame,found,left_eye_x\n").find("t.csv:1: column left_eye_y: header must begin"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n0,1,1,1,1,1,x,0,0,0,0,0,0,0,0,0,0,0,0\n").find("t.csv:2: column yaw_deg: 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n0,2,1,1,1,1,0,0,0,0,0,0,0,0,0,0,0,0,0\n").find("column found: must be 0 or 1"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n0,1,1,1,1,1,0,0,0,0,0,0,0,0,0,0,0,0,1.5\n").find("column au26: AU activation must be within 0..1"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n3,1,1,1,1,1,0,0,0,0,0,0,0,0,0,0,0,0,0\n3,1,1,1,1,1,0,0,0,0,0,0,0,0,0,0,0,0,0\n")
                .find("t.csv:3: column frame: frame numbers must increase"),
            std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n0,1,1\n").find("t.csv:2: 3 columns"), std::string::npos);
  EXPECT_NE(error_of(kHeader + "\n0,1,1,1,1,1,,0,0,0,0,0,0,0,0,0,0,0,0\n").find("column yaw_deg: empty"), std::string::npos);
  EXPECT_NE(error_of("").find("no header line"), std::string::npos);
  EXPECT_THROW((void)read_track_csv("/nonexistent.csv", faceover::FrameRate{}), faceover::Error);
}

TEST(AnimTrackCsv, UsesTheTrackersSequenceTimestampAndConfidenceColumns) {
  const std::string text = kHeader + ",sequence,timestamp_ns,status,confidence\n" +
                           "0,1,210,140,190,141,0,0,0,0.8,0.1,0,0,0,0,0,0,0,0,917,123456789012,tracked,0.625\n" +
                           "1,0,,,,,,,,,,0,0,0,0,0,0,0,0,918,123496789012,lost,0.000\n";
  const auto rows = parse_track_csv(text, "t.csv", faceover::FrameRate{});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].sample.source_sequence, 917u);
  EXPECT_EQ(rows[0].sample.source_timestamp_ns, 123456789012u);
  EXPECT_FLOAT_EQ(rows[0].sample.confidence, 0.625f);
  EXPECT_EQ(rows[1].sample.source_sequence, 918u);
  EXPECT_NE(error_of(kHeader + ",sequence\n0,1,1,1,1,1,0,0,0,0,0,0,0,0,0,0,0,0,0,-3\n").find("column sequence: '-3'"),
            std::string::npos);
}

TEST(AnimTrackCsv, ActivationColumnsTakeThePlaceOfTheZeroOneColumns) {
  const std::string text = kHeader + ",au26_activation,au16_activation\n" +
                           "0,1,210,140,190,141,0,0,0,0.6,0.1,0,0,0,0,0,0,0,0,0.35,\n" +
                           "1,1,210,140,190,141,0,0,0,0.6,0.1,0,0,0,0,0,1,0,1,0.8,0.25\n";
  const auto rows = parse_track_csv(text, "t.csv", faceover::FrameRate{});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FLOAT_EQ(rows[0].sample.au[7], 0.35f);  // au26 from its level, not its 0
  EXPECT_FLOAT_EQ(rows[0].sample.au[5], 0.0f);   // empty au16_activation: the 0/1 column
  EXPECT_FLOAT_EQ(rows[1].sample.au[7], 0.8f);
  EXPECT_FLOAT_EQ(rows[1].sample.au[5], 0.25f);
  EXPECT_NE(error_of(kHeader + ",au26_activation\n0,1,1,1,1,1,0,0,0,0,0,0,0,0,0,0,0,0,0,1.5\n").find("within 0..1"),
            std::string::npos);
}
