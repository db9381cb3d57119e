// The evaluation's own measures against hand-computed values (issue 12).
#include "faceover/tracker_reference/measures.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "faceover/support/error.h"

namespace {

using namespace faceover::tracker_reference;
constexpr double kDeg = M_PI / 180.0;

// A face whose eye contours are hexagons of radius 5 around the given centres and whose
// inner lips (61–63 above, 67–65 below) are `gap_px` apart; the rest on a line below.
Landmarks face(cv::Point2d right_eye, cv::Point2d left_eye, double gap_px) {
  Landmarks l{};
  for (int i = 0; i < kLandmarkCount; ++i) l[size_t(i)] = {100.0 + i, 250.0};
  for (int k = 0; k < 6; ++k) {
    const double a = k * M_PI / 3;
    l[size_t(36 + k)] = right_eye + cv::Point2d(5 * std::cos(a), 3 * std::sin(a));
    l[size_t(42 + k)] = left_eye + cv::Point2d(5 * std::cos(a), 3 * std::sin(a));
  }
  const double mx = 0.5 * (right_eye.x + left_eye.x), y = 200;
  for (int k = 0; k < 3; ++k) {
    l[size_t(61 + k)] = {mx - 5 + 5 * k, y};
    l[size_t(67 - k)] = {mx - 5 + 5 * k, y + gap_px};
  }
  return l;
}

TEST(ReferenceMeasures, EyeCentresAreTheMeanOfTheSixContourPointsAndRollComesFromTheEyeLine) {
  // Subject's right eye on the image's left at (100, 100), left eye at (160, 94): the
  // subject's left eye is higher, roll = atan(6/60) = +5.711°.
  const ReferenceFrame m = measure(face({100, 100}, {160, 94}, 4), {400, 300});
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.right_eye_px.x, 100, 1e-9);
  EXPECT_NEAR(m.right_eye_px.y, 100, 1e-9);
  EXPECT_NEAR(m.left_eye_px.x, 160, 1e-9);
  EXPECT_NEAR(m.left_eye_px.y, 94, 1e-9);
  EXPECT_NEAR(m.eye_separation_px, std::hypot(60, 6), 1e-9);
  EXPECT_NEAR(m.roll_rad / kDeg, 5.7106, 1e-3);
}

TEST(ReferenceMeasures, LipsApartIsAnInnerLipGapAboveTenthOfTheEyeSeparation) {
  // ES = 60: a 7 px gap is 0.1167 ES (apart), a 5.4 px gap 0.09 ES (not).
  const ReferenceFrame open = measure(face({100, 100}, {160, 100}, 7), {400, 300});
  EXPECT_NEAR(open.lip_gap, 7.0 / 60.0, 1e-9);
  EXPECT_TRUE(open.lips_apart);
  const ReferenceFrame closed = measure(face({100, 100}, {160, 100}, 5.4), {400, 300});
  EXPECT_NEAR(closed.lip_gap, 0.09, 1e-9);
  EXPECT_FALSE(closed.lips_apart);
}

TEST(ReferenceMeasures, RotationToAnglesHasTheMpeg4Signs) {
  const double t = 12 * kDeg;
  const double c = std::cos(t), s = std::sin(t);
  // About the image's x axis (y down): the face's forward −z tips towards +y = down.
  const Angles pitch = rotation_to_angles(cv::Matx33d(1, 0, 0, 0, c, -s, 0, s, c));
  EXPECT_NEAR(pitch.pitch_rad, t, 1e-12);
  EXPECT_NEAR(pitch.yaw_rad, 0, 1e-12);
  EXPECT_NEAR(pitch.roll_rad, 0, 1e-12);
  // R_y(+t) takes the forward (0,0,−1) to (−sin t, 0, −cos t): the nose to the image left
  // is a turn to the subject's right, yaw −t.
  const Angles yaw = rotation_to_angles(cv::Matx33d(c, 0, s, 0, 1, 0, -s, 0, c));
  EXPECT_NEAR(yaw.yaw_rad, -t, 1e-12);
  EXPECT_NEAR(yaw.pitch_rad, 0, 1e-12);
  // R_z(+t) turns +x towards +y (down): the subject's left eye drops, roll −t.
  const Angles roll = rotation_to_angles(cv::Matx33d(c, -s, 0, s, c, 0, 0, 0, 1));
  EXPECT_NEAR(roll.roll_rad, -t, 1e-12);
  EXPECT_NEAR(roll.yaw_rad, 0, 1e-12);
}

// The generic face turned by (yaw, pitch) and projected, on a face() whose eye centres sit
// near the projected eyes. `chin_pitch_deg` poses the chin's landmark alone: a silhouette
// point that does not follow the head (the outline's lowest point sliding along the jaw).
Landmarks posed_generic_face(double yaw_deg, double pitch_deg, cv::Size size, double chin_pitch_deg) {
  const auto project = [&](double pitch) {
    const double y = -yaw_deg * kDeg, p = pitch * kDeg;  // yaw +: R_y(−yaw); pitch +: R_x(+pitch)
    const cv::Matx33d ry(std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y));
    const cv::Matx33d rx(1, 0, 0, 0, std::cos(p), -std::sin(p), 0, std::sin(p), std::cos(p));
    cv::Vec3d rvec;
    cv::Rodrigues(cv::Mat(ry * rx), rvec);
    std::vector<cv::Point3d> model;
    for (const auto& g : generic_face()) model.push_back(g.position);
    std::vector<cv::Point2d> img;
    cv::projectPoints(model, rvec, cv::Vec3d(40, -20, 3000), assumed_camera(size), cv::noArray(), img);
    return img;
  };
  const std::vector<cv::Point2d> img = project(pitch_deg), chin = project(chin_pitch_deg);
  Landmarks l = face({280, 200}, {360, 200}, 4);
  for (std::size_t i = 0; i < img.size(); ++i) {
    const int lm = generic_face()[i].landmark;
    l[size_t(lm)] = lm == 8 ? chin[i] : img[i];
  }
  return l;
}

TEST(ReferenceMeasures, SolvePnPRecoversTheYawAndPitchOfAProjectedGenericFace) {
  const cv::Size size(640, 480);
  for (const auto& [yaw_deg, pitch_deg] : {std::pair{0.0, 0.0}, {15.0, 0.0}, {-10.0, 8.0}, {0.0, -12.0}}) {
    const ReferenceFrame m = measure(posed_generic_face(yaw_deg, pitch_deg, size, pitch_deg), size);
    ASSERT_TRUE(m.pose_valid);
    EXPECT_NEAR(m.yaw_rad / kDeg, yaw_deg, 0.05) << yaw_deg << "," << pitch_deg;
    EXPECT_NEAR(m.pitch_rad / kDeg, pitch_deg, 0.05) << yaw_deg << "," << pitch_deg;
  }
}

TEST(ReferenceMeasures, ThePitchWithoutTheChinIsTheRigidPointsPitchWhenTheChinSlides) {
  const cv::Size size(640, 480);
  for (const auto& [yaw_deg, pitch_deg] : {std::pair{0.0, 0.0}, {10.0, 8.0}, {-8.0, 15.0}, {4.0, -6.0}}) {
    SCOPED_TRACE(testing::Message() << yaw_deg << "," << pitch_deg);
    // A rigid face: both readings are the pose.
    const ReferenceFrame rigid = measure(posed_generic_face(yaw_deg, pitch_deg, size, pitch_deg), size);
    ASSERT_TRUE(rigid.pose_valid && rigid.pose_no_chin_valid);
    EXPECT_NEAR(rigid.pitch_rad / kDeg, pitch_deg, 0.05);
    EXPECT_NEAR(rigid.pitch_no_chin_rad / kDeg, pitch_deg, 0.05);
    // The chin's landmark follows the head by 0.3 of its pitch (cap12's chin moves 0.19 ES per
    // radian of the reference's pitch where the model's moves ~0.7): the five rigid points
    // still give the pose; the six-point fit does not.
    const ReferenceFrame sliding = measure(posed_generic_face(yaw_deg, pitch_deg, size, 0.3 * pitch_deg), size);
    ASSERT_TRUE(sliding.pose_valid && sliding.pose_no_chin_valid);
    EXPECT_NEAR(sliding.pitch_no_chin_rad / kDeg, pitch_deg, 0.05);
    // Head down, the six-point pitch is compressed towards 0 (8° → ~7°, 15° → ~12.5°).
    if (pitch_deg > 0) {
      EXPECT_LT(sliding.pitch_rad / kDeg, pitch_deg - 0.8);
      EXPECT_GT(sliding.pitch_rad / kDeg, 0.0);
    }
  }
}

TEST(ReferenceStatistics, MedianPercentilePearsonAndF1ByHand) {
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(median({4, 1, 2, 3}), 2.5);
  EXPECT_DOUBLE_EQ(percentile({0, 10, 20, 30, 40}, 95), 38);  // position 3.8
  EXPECT_TRUE(std::isnan(median({})));
  // (1,2,3,4) vs (1,3,2,4): Σdd = 4, Σd² = 5 and 5 → 0.8.
  EXPECT_NEAR(pearson({1, 2, 3, 4}, {1, 3, 2, 4}), 0.8, 1e-12);
  EXPECT_NEAR(pearson({1, 2, 3}, {7, 5, 3}), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(pearson({1, 1, 1}, {1, 2, 3})));
  EXPECT_NEAR(slope({0, 1, 2}, {1, 3, 5}), 2.0, 1e-12);
  EXPECT_NEAR(slope({1, 2, 3, 4}, {1, 3, 2, 4}), 0.8, 1e-12);  // Σdd/Σd² = 4/5
  F1 f{3, 1, 2, 10};
  EXPECT_NEAR(f.f1(), 6.0 / 9.0, 1e-12);
  EXPECT_TRUE(std::isnan(F1{}.f1()));
}

TEST(ReferenceScoring, ClipScoreByHand) {
  // Four frames; the reference face has ES 60 (eyes at (100,100) and (160,100)).
  const cv::Size size(400, 300);
  std::vector<ReferenceRow> ref;
  const double gaps[] = {3, 9, 9, 3};  // lips apart on frames 1 and 2
  for (int f = 0; f < 4; ++f) ref.push_back({f, 0, true, face({100, 100}, {160, 100}, gaps[f])});
  std::vector<TrackerRow> trk(4);
  for (int f = 0; f < 4; ++f) {
    trk[size_t(f)].frame = f;
    trk[size_t(f)].found = true;
    trk[size_t(f)].right_eye_px = {100, 100};
    trk[size_t(f)].left_eye_px = {160, 100};
  }
  trk[0].left_eye_px = {163, 100};      // 0.05 ES off
  trk[0].roll_deg = 1.0;
  trk[1].right_eye_px = {100, 107.2};   // 0.12 ES off: not within 0.10
  trk[1].au26 = 1;                      // true positive
  trk[2].found = false;                 // a miss (and a false negative of AU26)
  trk[3].right_eye_px += cv::Point2d(60, 0);  // 1 ES to the side: on no face
  trk[3].left_eye_px += cv::Point2d(60, 0);
  const ClipScore s = score_clip(trk, ref, size);
  EXPECT_EQ(s.frames, 4);
  EXPECT_EQ(s.reference_frames, 4);
  EXPECT_EQ(s.scored_frames, 2);
  EXPECT_DOUBLE_EQ(s.coverage, 0.5);
  // Eye errors {0.05, 0, 0, 0.12}: median 0.025, p95 at position 2.85: 0.05 + 0.85·0.07.
  EXPECT_NEAR(s.eye_median_es, 0.025, 1e-9);
  EXPECT_NEAR(s.eye_p95_es, 0.1095, 1e-9);
  EXPECT_DOUBLE_EQ(s.eye_within_010, 0.25);  // frame 0 only, of 4 reference frames
  EXPECT_NEAR(s.roll_median_deg, 0.5, 1e-9);  // |1 − 0| and |0 − 0|: the CSV's roll column, not the eyes
  EXPECT_NEAR(s.roll_bias_deg, 0.5, 1e-9);    // signed: +1 and 0
  EXPECT_EQ(s.au26.true_pos, 1);
  EXPECT_EQ(s.au26.false_neg, 1);
  EXPECT_EQ(s.au26.false_pos, 0);
  EXPECT_EQ(s.au26.true_neg, 2);

  // The same frames one by one (FrameScore), and as the CSV tracker_score --frames writes.
  std::vector<FrameScore> frames;
  const ClipScore again = score_clip(trk, ref, size, &frames);
  EXPECT_EQ(again.scored_frames, s.scored_frames);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_TRUE(frames[0].on_face && frames[1].on_face);
  EXPECT_FALSE(frames[2].found || frames[2].on_face);
  EXPECT_TRUE(frames[3].found && !frames[3].on_face);
  EXPECT_NEAR(frames[3].midpoint_error_es, 1.0, 1e-9);
  EXPECT_NEAR(frames[0].midpoint_error_es, 0.025, 1e-9);  // one eye 0.05 off moves the midpoint half that
  EXPECT_NEAR(frames[0].left_error_es, 0.05, 1e-9);
  EXPECT_NEAR(frames[0].left_along_es, 0.05, 1e-9);   // 3 px towards the image's right
  EXPECT_NEAR(frames[0].left_across_es, 0.0, 1e-9);
  EXPECT_NEAR(frames[1].right_across_es, 0.12, 1e-9);  // 7.2 px down
  EXPECT_NEAR(frames[1].right_along_es, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(frames[0].roll_deg, 1.0);
  EXPECT_TRUE(frames[1].au26 && frames[1].lips_apart);
  const auto path = std::filesystem::temp_directory_path() / ("frames_" + std::to_string(::getpid()) + ".csv");
  write_frame_scores_csv(path, frames);
  std::ifstream in(path);
  std::string header, row0;
  std::getline(in, header);
  std::getline(in, row0);
  EXPECT_EQ(header.rfind("frame,actor_seen,found,on_face,midpoint_error_es,left_error_es,", 0), 0u) << header;
  EXPECT_EQ(row0.rfind("0,1,1,1,0.0250,0.0500,0.0000,0.0500,0.0000,", 0), 0u) << row0;
  std::filesystem::remove(path);
  EXPECT_THROW(write_frame_scores_csv("/nonexistent/dir/frames.csv", frames), faceover::Error);
}

// Issue 12 session 14: the face scored against is the actor's, followed by continuity,
// not whichever reference face lies nearest the tracker.
TEST(ReferenceScoring, TheActorIsTheFirstLargestFaceFollowedFrameToFrameAndABystanderIsNotIt) {
  const cv::Size size(400, 300);
  const auto actor_at = [](double mid_x) { return face({mid_x - 30, 100}, {mid_x + 30, 100}, 3); };  // ES 60
  const Landmarks bystander = face({300, 100}, {340, 100}, 3);                                       // ES 40
  std::vector<ReferenceRow> ref{
      {0, 0, true, bystander},   {0, 1, true, actor_at(130)},  // the larger is the actor, whatever its index
      {1, 0, true, actor_at(160)}, {1, 1, true, bystander},    // moved 0.5 ES: still the actor
      {2, 0, true, bystander},                                  // the reference missed the actor
      {3, 0, true, actor_at(250)},                              // 1.5 ES in two frames: the actor
      {4, 0, true, actor_at(322)},                              // 1.2 ES in one frame: someone else
  };
  const auto actor = actor_faces(ref, size);
  ASSERT_EQ(actor.size(), 3u);
  for (const auto& [frame, mid_x] : {std::pair{0, 130.0}, std::pair{1, 160.0}, std::pair{3, 250.0}}) {
    ASSERT_TRUE(actor.count(frame)) << frame;
    EXPECT_NEAR(0.5 * (actor.at(frame).left_eye_px.x + actor.at(frame).right_eye_px.x), mid_x, 1e-9) << frame;
  }
  EXPECT_NEAR(actor.at(0).eye_separation_px, 60, 1e-9);

  std::vector<TrackerRow> trk(5);
  const double tracker_mid[] = {130, 320, 160, 250, 322};  // frame 1: on the bystander
  for (int f = 0; f < 5; ++f) {
    trk[size_t(f)].frame = f;
    trk[size_t(f)].found = true;
    trk[size_t(f)].right_eye_px = {tracker_mid[f] - 30, 100};
    trk[size_t(f)].left_eye_px = {tracker_mid[f] + 30, 100};
  }
  const ClipScore s = score_clip(trk, ref, size);
  EXPECT_EQ(s.frames_without_actor, 2);  // frames 2 and 4
  EXPECT_EQ(s.reference_frames, 3);
  EXPECT_EQ(s.scored_frames, 2);         // frames 0 and 3; frame 1 is on the bystander
  EXPECT_DOUBLE_EQ(s.coverage, 2.0 / 3.0);
}

TEST(ReferenceScoring, GainsAreTheSlopesOfTheTrackersAnglesOnTheReferencesAndRTheirCorrelation) {
  const cv::Size size(640, 480);
  const double yaws[] = {4, -4, 0, 8, -8}, pitches[] = {-6, -3, 0, 5, 10};
  // chin_follows 1: a rigid face; 0.3: the chin's landmark slides (follows 0.3 of the pitch).
  for (const double chin_follows : {1.0, 0.3}) {
    SCOPED_TRACE(chin_follows);
    std::vector<ReferenceRow> ref;
    std::vector<TrackerRow> trk;
    std::vector<double> ref_pitch, ref_yaw, trk_pitch, trk_yaw, nose;
    for (int f = 0; f < 5; ++f) {
      ref.push_back({f, 0, true, posed_generic_face(yaws[f], pitches[f], size, chin_follows * pitches[f])});
      const ReferenceFrame m = measure(ref.back().landmarks, size);
      ASSERT_TRUE(m.pose_valid);
      TrackerRow t;
      t.frame = f;
      t.found = true;
      t.right_eye_px = m.right_eye_px;
      t.left_eye_px = m.left_eye_px;
      t.pitch_deg = 2 * pitches[f] + 1;  // twice the head's pitch
      t.yaw_deg = 0.5 * yaws[f];         // half its yaw
      trk.push_back(t);
      ref_pitch.push_back(m.pitch_rad / kDeg);
      ref_yaw.push_back(m.yaw_rad / kDeg);
      nose.push_back(m.nose_offset);
      trk_pitch.push_back(t.pitch_deg);
      trk_yaw.push_back(t.yaw_deg);
    }
    const ClipScore s = score_clip(trk, ref, size);
    ASSERT_EQ(s.scored_frames, 5);
    // The gains are the slopes of the tracker's angle on the reference's six-point reading.
    EXPECT_NEAR(s.pitch_gain, slope(ref_pitch, trk_pitch), 1e-9);
    EXPECT_NEAR(s.yaw_gain, slope(ref_yaw, trk_yaw), 1e-9);
    EXPECT_NEAR(s.pitch_r, pearson(trk_pitch, ref_pitch), 1e-9);
    // The reference's own nose offset against its yaw: a rigid generic face turned
    // ±8° moves its nose tip by its depth × sin(yaw), so the ceiling is all but 1.
    EXPECT_NEAR(s.yaw_nose_ceiling_r, pearson(nose, ref_yaw), 1e-9);
    EXPECT_GT(s.yaw_nose_ceiling_r, 0.99);
    // Against the five rigid points: 2 (the slope of 2·p + 1 on p), whatever the chin does.
    EXPECT_NEAR(s.pitch_no_chin_gain, 2.0, 0.02);
    EXPECT_NEAR(s.pitch_no_chin_r, 1.0, 1e-3);
    EXPECT_NEAR(s.pitch_no_chin_range_deg, 0.5 * (9.0 - -5.4), 0.05);  // p95 9, p5 −5.4 of −6…10
    if (chin_follows == 1.0) {
      EXPECT_NEAR(s.pitch_gain, 2.0, 0.02);
      EXPECT_NEAR(s.yaw_gain, 0.5, 0.01);
    } else {
      EXPECT_GT(s.pitch_gain, 2.1);  // the compressed reading makes the same tracker look over-amplified
    }
  }
}

// A face with level eyes at (100,100)/(160,100) (ES 60), brows `brow_px` above the eye
// line, mouth corners `width_px` apart, rotated by `roll_deg` about the eye midpoint.
Landmarks expressive_face(double brow_px, double width_px, double roll_deg = 0) {
  Landmarks l = face({100, 100}, {160, 100}, 4);
  for (int i = 17; i <= 26; ++i) l[size_t(i)] = {90.0 + 8 * (i - 17), 100 - brow_px};
  l[48] = {130 - width_px / 2, 190};
  l[54] = {130 + width_px / 2, 190};
  const cv::Matx23d r = cv::getRotationMatrix2D(cv::Point2f(130, 100), roll_deg, 1.0);
  for (auto& p : l) p = {r(0, 0) * p.x + r(0, 1) * p.y + r(0, 2), r(1, 0) * p.x + r(1, 1) * p.y + r(1, 2)};
  return l;
}

TEST(ReferenceMeasures, BrowHeightMouthWidthEyeOpeningAndNoseOffsetInEyeSeparationsWhateverTheRoll) {
  for (const double roll : {0.0, 12.0}) {
    SCOPED_TRACE(roll);
    const ReferenceFrame m = measure(expressive_face(18, 40, roll), {400, 300});
    ASSERT_TRUE(m.valid);
    EXPECT_NEAR(m.nose_offset, 0.0, 1e-9);  // face() puts landmark 30 straight below the eye midpoint
    // The nose tip 9 px towards the subject's left (the image's right) before the roll.
    Landmarks turned = expressive_face(18, 40, 0);
    turned[30] = {139, 160};
    const cv::Matx23d r = cv::getRotationMatrix2D(cv::Point2f(130, 100), roll, 1.0);
    for (auto& q : turned) q = {r(0, 0) * q.x + r(0, 1) * q.y + r(0, 2), r(1, 0) * q.x + r(1, 1) * q.y + r(1, 2)};
    EXPECT_NEAR(measure(turned, {400, 300}).nose_offset, 9.0 / 60, 1e-9);
    EXPECT_NEAR(m.brow_height, 18.0 / 60, 1e-9);
    EXPECT_NEAR(m.mouth_width, 40.0 / 60, 1e-9);
    // Lid gaps |37−41| = |38−40| = 2 · 3 · sin 60° of the hexagon (face()).
    EXPECT_NEAR(m.eye_opening, 6 * std::sin(M_PI / 3) / 60, 1e-9);
  }
}

// The roll's gain is the slope of the tracker's roll on the reference's eye-line roll, its
// bias the median signed difference: a tracker reading 0.8 of the roll, tilted 2°, on a
// face rolled −10…+10°.
TEST(ReferenceScoring, RollGainAndBiasByHand) {
  std::vector<ReferenceRow> ref;
  std::vector<TrackerRow> trk;
  int f = 0;
  for (const double roll : {-10.0, -5.0, 0.0, 5.0, 10.0}) {
    ref.push_back({f, 0, true, expressive_face(18, 40, roll)});
    const ReferenceFrame m = measure(ref.back().landmarks, {400, 300});
    ASSERT_TRUE(m.valid);
    EXPECT_NEAR(std::abs(m.roll_rad / kDeg), std::abs(roll), 1e-6);
    TrackerRow t;
    t.frame = f++;
    t.found = true;
    t.right_eye_px = m.right_eye_px;
    t.left_eye_px = m.left_eye_px;
    t.roll_deg = 0.8 * (m.roll_rad / kDeg) - 2;
    trk.push_back(t);
  }
  const ClipScore s = score_clip(trk, ref, {400, 300});
  ASSERT_EQ(s.scored_frames, 5);
  EXPECT_NEAR(s.roll_gain, 0.8, 1e-9);
  // Signed errors −0.2·roll − 2 = {0, −1, −2, −3, −4}: median −2; |errors| median 2.
  EXPECT_NEAR(s.roll_bias_deg, -2.0, 1e-9);
  EXPECT_NEAR(s.roll_median_deg, 2.0, 1e-9);
}

TEST(ReferenceMeasures, AuProxiesAgainstTheNeutralFaceByHand) {
  ReferenceFrame n;
  n.valid = true;
  n.brow_height = 0.30;
  n.mouth_width = 0.70;
  n.eye_opening = 0.09;
  auto f = n;
  EXPECT_FALSE(au_proxies(f, n).au2 || au_proxies(f, n).au4 || au_proxies(f, n).au6 || au_proxies(f, n).au12);
  f.brow_height = 0.36;  // +0.06 ≥ 0.05
  EXPECT_TRUE(au_proxies(f, n).au2);
  EXPECT_FALSE(au_proxies(f, n).au4);
  f.brow_height = 0.34;  // +0.04 < 0.05
  EXPECT_FALSE(au_proxies(f, n).au2);
  f.brow_height = 0.25;  // −0.05 ≤ −0.04
  EXPECT_TRUE(au_proxies(f, n).au4);
  f = n;
  f.eye_opening = 0.06;  // narrowed without a smile: a blink, not AU6
  EXPECT_FALSE(au_proxies(f, n).au6);
  f.mouth_width = 0.77;  // +0.07 ≥ 0.06: lip corners pulled
  EXPECT_TRUE(au_proxies(f, n).au12);
  EXPECT_TRUE(au_proxies(f, n).au6);
  f.eye_opening = 0.08;  // −0.01: not narrowed enough
  EXPECT_FALSE(au_proxies(f, n).au6);
  EXPECT_TRUE(au_proxies(f, n).au12);
  f.valid = false;
  EXPECT_FALSE(au_proxies(f, n).au12);
}

TEST(ReferenceScoring, WrinkleAusAgainstTheProxiesOfTheClipsMedianFace) {
  // Five frames; brows raised on frame 3, lip corners pulled on frame 4 (the median face is
  // the neutral one of frames 0–2).
  const cv::Size size(400, 300);
  std::vector<ReferenceRow> ref;
  const double brow[] = {18, 18, 18, 24, 18}, width[] = {40, 40, 40, 40, 46};
  for (int f = 0; f < 5; ++f) ref.push_back({f, 0, true, expressive_face(brow[f], width[f])});
  std::vector<TrackerRow> trk(5);
  for (int f = 0; f < 5; ++f) {
    trk[size_t(f)].frame = f;
    trk[size_t(f)].found = true;
    trk[size_t(f)].right_eye_px = {100, 100};
    trk[size_t(f)].left_eye_px = {160, 100};
  }
  trk[3].au2 = 1;  // hit
  trk[0].au2 = 1;  // false alarm
  trk[4].au6 = trk[4].au12 = 1;  // AU12 hit, AU6 false alarm (the eyes did not narrow)
  trk[1].au12 = 1;
  trk[1].found = false;  // a miss: its AU12 does not count
  const ClipScore s = score_clip(trk, ref, size);
  EXPECT_EQ(s.au2.true_pos, 1);
  EXPECT_EQ(s.au2.false_pos, 1);
  EXPECT_EQ(s.au2.false_neg, 0);
  EXPECT_NEAR(s.au2.f1(), 2.0 / 3, 1e-12);
  EXPECT_EQ(s.au12.true_pos, 1);
  EXPECT_EQ(s.au12.false_pos, 0);
  EXPECT_DOUBLE_EQ(s.au12.f1(), 1.0);
  EXPECT_EQ(s.au6.false_pos, 1);
  EXPECT_DOUBLE_EQ(s.au6.f1(), 0.0);  // 2·0 / (0 + 1 + 0)
  EXPECT_EQ(s.au4.true_pos + s.au4.false_pos + s.au4.false_neg, 0);
  EXPECT_DOUBLE_EQ(s.au6_with_au12, 1.0);  // the one frame with either had both
}

TEST(ReferenceCsv, RoundTripAndErrorsNameTheFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path() / "faceover_reference_csv_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "ref.csv";
  std::vector<ReferenceRow> rows{{0, 0, true, face({100, 100}, {160, 94}, 4)},
                                 {1, 0, false, face({101, 100}, {161, 94}, 8)}};
  write_reference_csv(path, {400, 300}, rows);
  cv::Size size;
  const auto back = read_reference_csv(path, &size);
  EXPECT_EQ(size, cv::Size(400, 300));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FALSE(back[1].detected);
  EXPECT_NEAR(back[1].landmarks[62].y, rows[1].landmarks[62].y, 0.05);
  {
    std::ofstream bad(dir / "bad.csv");
    bad << "# face_reference frame_size 400x300\nframe,face,detected,x0\n0,0,1,abc\n";
  }
  try {
    read_reference_csv(dir / "bad.csv");
    FAIL() << "malformed CSV accepted";
  } catch (const faceover::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
  }
  {
    std::ofstream bad(dir / "trk.csv");
    bad << "frame,found,left_eye_x\n0,1,3\n";
  }
  try {
    read_tracker_csv(dir / "trk.csv");
    FAIL() << "tracker CSV without its columns accepted";
  } catch (const faceover::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing column 'left_eye_y'"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
