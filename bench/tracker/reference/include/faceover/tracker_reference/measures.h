// faceover/tracker_reference/measures.h — the independent evaluation of the face tracker
// (issue 12, docs/tracker.md "Evaluation"): what a 68-point landmark reference says about
// one frame, and how a faceover-track CSV is scored against a clip of such frames.
//
// This is evaluation tooling, never linked into the product. It depends on OpenCV only;
// the landmarks come from dlib's 68-point shape predictor in the face_reference tool.
// It deliberately re-derives the MPEG-4 angle signs instead of calling the tracker's
// pose code: a sign error shared by both would be invisible to the evaluation.
//
// Landmarks: the iBUG 300-W 68-point numbering (0-based, as dlib emits them). Points
// 36–41 are the eye contour on the image's left (the subject's right eye), 42–47 the one
// on the image's right (the subject's left eye), 60–67 the inner lip contour.
// Units: image pixels (x right, y down), angles in radians with the MPEG-4 signs of the
// tracker (pitch > 0 head down, yaw > 0 turn to the subject's left, roll > 0 the
// subject's left eye rises), lengths relative to the reference's eye separation (ES).
// Threading: free functions, reentrant. Errors: functions return invalid results
// (`valid == false`), never throw, except the CSV readers (faceover::Error naming the
// file, line and column).
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace faceover::tracker_reference {

inline constexpr int kLandmarkCount = 68;
using Landmarks = std::array<cv::Point2d, kLandmarkCount>;

/// The six-point generic 3-D face (nose tip 30, chin 8, outer eye corners 36 and 45,
/// mouth corners 48 and 54) in a camera-aligned frame: x to the image right, y down, z
/// away from the camera, nose tip at the origin, arbitrary units (the widely used model
/// of the OpenCV head-pose examples, y and z flipped into this frame).
struct GenericFacePoint {
  int landmark;
  cv::Point3d position;
};
const std::array<GenericFacePoint, 6>& generic_face();

/// What the reference says about one face in one frame.
struct ReferenceFrame {
  bool valid = false;
  cv::Point2d left_eye_px;    ///< subject's left eye: mean of landmarks 42–47
  cv::Point2d right_eye_px;   ///< subject's right eye: mean of landmarks 36–41
  double eye_separation_px = 0;
  double roll_rad = 0;        ///< from the eye line: atan((REy − LEy)/(LEx − REx))
  double yaw_rad = 0, pitch_rad = 0;  ///< cv::solvePnP of generic_face(), see rotation_to_angles()
  bool pose_valid = false;
  /// The pitch of the same solve without the chin (landmark 8), iterated from the six-point
  /// pose; a second reading, not the bar's (issue 12, session 10, docs/tracker.md "Pitch:
  /// what the nose's movement measures"). Landmark 8 is the lowest point of the face's
  /// outline, a silhouette point (head tipped back, it lies on the jaw's underside), not a
  /// point fixed on the chin: on cap12 it moves 0.19 ES per radian of the reference's pitch
  /// where the model's rigid chin would move ~0.64, so the six-point fit reads less pitch
  /// than the rigid points (nose tip, eye and mouth corners) show — 1/1.36 of it on cap12.
  double pitch_no_chin_rad = 0;
  bool pose_no_chin_valid = false;
  double lip_gap = 0;         ///< inner-lip gap in ES: mean |61−67|, |62−66|, |63−65|
  bool lips_apart = false;    ///< lip_gap > kLipsApartGap
  // Geometry behind the wrinkle-AU proxies (AuProxyRule), in ES, measured in the eye
  // line's frame so that roll does not change them.
  double brow_height = 0;     ///< mean height of the brow landmarks 17–26 above the eye line
  double mouth_width = 0;     ///< |54 − 48|, the mouth corners
  double eye_opening = 0;     ///< mean lid gap |37−41|, |38−40|, |43−47|, |44−46|
  /// The nose tip (landmark 30) from the eye midpoint along the eye line, ES (+ = towards
  /// the subject's left): the 2-D cue a nose-offset yaw reads. Correlated with the same
  /// frame's yaw_rad it is the ceiling of any such yaw on a clip (ClipScore::yaw_nose_ceiling_r).
  double nose_offset = 0;
};
inline constexpr double kLipsApartGap = 0.10;

/// Landmark proxies of the tracker's wrinkle AUs (issue 12). They are geometry, not an AU
/// detector (none is packaged for Debian): each compares one frame with the clip's median
/// face, taken as its neutral, in ES. Set before any tracker figure was seen, never fitted.
///   AU2  brows raised   : brow_height ≥ median + brow_raise
///   AU4  brows lowered  : brow_height ≤ median − brow_lower
///   AU12 lip corners out: mouth_width ≥ median + corner_pull
///   AU6  cheek raise    : eye_opening ≤ median − eye_narrow, with AU12 (a narrowing without
///                         a smile is a blink or a squint, AU45/AU7, not a cheek raise)
struct AuProxyRule {
  double brow_raise = 0.05, brow_lower = 0.04, corner_pull = 0.06, eye_narrow = 0.02;
};
struct AuProxies {
  bool au2 = false, au4 = false, au6 = false, au12 = false;
};
/// `neutral` holds the clip's medians of brow_height, mouth_width and eye_opening.
AuProxies au_proxies(const ReferenceFrame& frame, const ReferenceFrame& neutral, const AuProxyRule& rule = {});

/// Yaw, pitch and roll (MPEG-4 signs) of a rotation taking the generic face's frame to
/// the camera's (the R of solvePnP). The face looks along −z of its frame, its eye axis
/// is +x: yaw = atan2(n.x, −n.z), pitch = atan2(n.y, √(n.x² + n.z²)) with n = R·(0,0,−1),
/// roll = atan2(−e.y, e.x) with e = R·(1,0,0).
struct Angles {
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;
};
Angles rotation_to_angles(const cv::Matx33d& r);

/// The pinhole camera assumed for every clip (no calibration is known): focal length =
/// the frame's width in pixels, principal point at the frame centre, no distortion.
cv::Matx33d assumed_camera(cv::Size frame_size);

/// All measures of one face's landmarks in a frame of `frame_size`.
ReferenceFrame measure(const Landmarks& landmarks, cv::Size frame_size);

// ---------------------------------------------------------------------------------------
// Scoring a faceover-track CSV against a clip's reference.

/// One row of faceover-track's CSV, the columns the evaluation reads.
struct TrackerRow {
  int frame = 0;
  bool found = false;
  cv::Point2d left_eye_px, right_eye_px;
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
  double mouth_height = 0;
  int au26 = 0;
  int au2 = 0, au4 = 0, au6 = 0, au12 = 0;  ///< the wrinkle detectors' 0/1 states
};
/// Reads a faceover-track CSV by column name (docs/tracker.md). Throws faceover::Error.
std::vector<TrackerRow> read_tracker_csv(const std::filesystem::path& path);

/// One face of one frame in a reference CSV (face_reference's output).
struct ReferenceRow {
  int frame = 0;
  int face = 0;             ///< index of the face within the frame
  bool detected = true;     ///< false: the box came from the previous frame's landmarks
  Landmarks landmarks{};
};
/// Reads face_reference's CSV. Throws faceover::Error.
std::vector<ReferenceRow> read_reference_csv(const std::filesystem::path& path, cv::Size* frame_size = nullptr);
/// Writes it atomically; `frame_size` goes into the header line.
void write_reference_csv(const std::filesystem::path& path, cv::Size frame_size, const std::vector<ReferenceRow>& rows);

// Statistics.
double median(std::vector<double> v);                  ///< NaN when empty
double percentile(std::vector<double> v, double p);    ///< p in 0..100, linear interpolation; NaN when empty
double pearson(const std::vector<double>& a, const std::vector<double>& b);  ///< NaN when undefined
/// Least-squares slope of `y` on `x` (cov/var(x)); NaN when undefined.
double slope(const std::vector<double>& x, const std::vector<double>& y);
struct F1 {
  int true_pos = 0, false_pos = 0, false_neg = 0, true_neg = 0;
  double f1() const;  ///< 2TP/(2TP+FP+FN); NaN when there is no positive on either side
};

/// A clip's scores (docs/tracker.md lists the definitions).
struct ClipScore {
  int frames = 0;               ///< frames of the clip (tracker CSV rows)
  int reference_frames = 0;     ///< frames where the reference has the actor's face (actor_faces())
  /// Frames where the reference has faces but none is the actor's (it missed the actor —
  /// an arm across the face, motion blur — and saw only others): not scored.
  int frames_without_actor = 0;
  int scored_frames = 0;        ///< reference face present and the tracker found one on it
  double coverage = 0;          ///< scored_frames / reference_frames
  double eye_median_es = 0, eye_p95_es = 0;  ///< per eye, pooled over both eyes
  double eye_within_010 = 0;    ///< share of reference frames with both eyes within 0.10 ES
  double roll_median_deg = 0;   ///< median |tracker roll − reference roll|
  /// Median signed tracker − reference roll (a constant tilt, the actor's own), and the
  /// least-squares slope of the tracker's roll on the reference's (below 1: the tracker
  /// reads the head's roll short; issue 12 session 13, docs/tracker.md "Roll: templates
  /// that follow the eye line").
  double roll_bias_deg = 0, roll_gain = 0;
  double yaw_r = 0, pitch_r = 0, mouth_r = 0;
  double yaw_range_deg = 0, pitch_range_deg = 0;  ///< reference's (p95 − p5) / 2
  double yaw_gain = 0, pitch_gain = 0;  ///< least-squares slope of the tracker's angle on the reference's
  /// The tracker's pitch against ReferenceFrame::pitch_no_chin_rad (a second reading, not
  /// the bar's): Pearson r, slope, and that reading's (p95 − p5) / 2.
  double pitch_no_chin_r = 0, pitch_no_chin_gain = 0, pitch_no_chin_range_deg = 0;
  /// Pearson r of the reference's own ReferenceFrame::nose_offset with its yaw, over the
  /// frames yaw_r is taken on: what a yaw read from the nose's sideways offset could reach
  /// with the reference's very landmarks (issue 12 session 12, docs/tracker.md "Yaw's
  /// ceiling on the validation clips"). A property of the clip and the reference, not of the tracker.
  double yaw_nose_ceiling_r = 0;
  F1 au26;
  /// The tracker's wrinkle AUs against the landmark proxies (AuProxyRule), found frames
  /// and misses alike (a frame the tracker missed counts as a negative), and how often
  /// AU6 and AU12 fired together where either fired (1 = never separated).
  F1 au2, au4, au6, au12;
  double au6_with_au12 = 0;
};

/// The tracker "found" the face of a frame when its eye midpoint lies within this many
/// reference eye separations of the reference's; a face found elsewhere is a miss.
inline constexpr double kOnFaceEs = 0.5;

/// How far the actor's face may move between two frames the reference sees it on: this
/// many of its eye separations per frame elapsed. Set before any score was read: a
/// close-up's head does not cross one eye separation in one frame (30 ES a second at
/// 30 fps), while a bystander's face lies three and more away (facefilter_supporter's crowd).
inline constexpr double kActorStepEsPerFrame = 1.0;

/// The actor's face on each frame of the reference, followed by continuity: on the first
/// frame with a valid face the largest (eye separation; the close-up camera's subject,
/// the cold start's rule), on each later frame the valid face whose eye midpoint is
/// nearest the actor's last one, if within kActorStepEsPerFrame × (frames since) of the
/// last one's eye separations. A frame where the reference does not see the actor has no
/// entry. Issue 12 session 14: scoring against the face nearest the tracker counted a
/// tracker on the actor as lost where the reference had missed the actor and seen only a
/// bystander, and a tracker on a bystander as found.
std::map<int, ReferenceFrame> actor_faces(const std::vector<ReferenceRow>& reference, cv::Size frame_size);

/// One frame of a scored clip, what ClipScore pools (issue 12 session 14): so that a cell
/// can be traced to its frames without a script of one's own. Angles in degrees with the
/// tracker's MPEG-4 signs, lengths in the reference's eye separations.
struct FrameScore {
  int frame = 0;
  bool actor_seen = false;   ///< the reference has the actor's face (actor_faces()); nothing else is set when not
  bool found = false;        ///< the tracker found a face
  bool on_face = false;      ///< found, its eye midpoint within kOnFaceEs of the actor's: a scored frame
  double midpoint_error_es = 0;  ///< the eye midpoints' distance (0 when not found)
  /// Per eye (on_face only): |tracker − reference|, and its parts along the reference's eye
  /// line (+ towards the subject's left, the image's right) and across it (+ down).
  double left_error_es = 0, right_error_es = 0;
  double left_along_es = 0, left_across_es = 0, right_along_es = 0, right_across_es = 0;
  double roll_deg = 0, reference_roll_deg = 0;
  double yaw_deg = 0, reference_yaw_deg = 0, pitch_deg = 0, reference_pitch_deg = 0;
  bool reference_pose_valid = false;
  double mouth_height = 0, reference_lip_gap = 0;
  bool au26 = false, lips_apart = false;
};

/// Scores a clip against the actor's face (actor_faces()) on each frame the reference
/// sees it on, then the measures of ClipScore. A tracker whose eye midpoint lies further
/// than kOnFaceEs from the actor's — on someone else — has not found the face. With
/// `frames`, also one FrameScore per tracker row on a frame where the reference has a face.
ClipScore score_clip(const std::vector<TrackerRow>& tracker, const std::vector<ReferenceRow>& reference,
                     cv::Size frame_size, std::vector<FrameScore>* frames = nullptr);

/// Writes FrameScores as a CSV with a header line (atomically; columns named as the fields).
/// Throws faceover::Error naming the file when it cannot be written.
void write_frame_scores_csv(const std::filesystem::path& path, const std::vector<FrameScore>& frames);

}  // namespace faceover::tracker_reference
