// faceover/tracker/tracker.h — the face tracker of the Prometheus paper (§3.1): eyes,
// skin, head sides, head pose (FAPs 48–50), mouth AUs 16/20/26 and wrinkle AUs
// 2/4/6/9/12, one Observation per BGR frame, and the feedback display of Fig. 8.
//
// Input: cv::Mat CV_8UC3 BGR frames of any size, in order. The tracker keeps state
// between frames (templates, last eye positions, skin model, neutral head, adaptive
// thresholds): feed it one video stream.
// Cold start: without a profile the first frames are searched with OpenCV's Haar
// cascades (opencv-data); the first frame where a face and both eyes are found gives
// the actor's eye templates, the skin sample and the neutral head. With a profile the
// actor's templates are matched from the first frame (searching the whole frame).
// Errors: the constructor throws faceover::Error if the cascades cannot be loaded;
// track() never throws for a bad frame (empty, not 8-bit 3-channel): it returns
// found = false with status BadFrame.
// Threading: not thread-safe; one thread drives a FaceTracker.
// Units: pixels of the input frame, radians with MPEG-4 signs (pose.h), mouth sizes in
// eye separations, durations in microseconds.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "faceover/tracker/brows.h"
#include "faceover/tracker/eyes.h"
#include "faceover/tracker/head.h"
#include "faceover/tracker/mouth.h"
#include "faceover/tracker/pose.h"
#include "faceover/tracker/profile.h"
#include "faceover/tracker/skin.h"
#include "faceover/tracker/wrinkles.h"

namespace faceover::tracker {

/// The action units the tracker reports, in Observation::aus order.
enum class ActionUnit : uint32_t { Au2 = 1, Au4, Au6, Au9, Au12, Au16, Au20, Au26 };
inline constexpr std::size_t kActionUnitCount = 8;
/// Observation::aus' index of `a`.
constexpr std::size_t au_index(ActionUnit a) { return static_cast<std::size_t>(a) - 1; }
/// FACS number of the AU at Observation::aus[i]: 2, 4, 6, 9, 12, 16, 20, 26.
int facs_number(std::size_t index);

struct AuReading {
  /// Wrinkle score (mean Sobel magnitude), mouth measure (width/height in ES), for AU12 from
  /// the lip corners their distance (ES), or, for AU2/AU4 with BrowCue::Position, the brows'
  /// raise above neutral in ES (AU4: the lowering, −raise).
  double score = 0;
  double threshold = 0;  ///< threshold in force this frame (same units as score)
  int state = 0;         ///< bivalent output 0/1 (the paper's)
  float intensity = 0;   ///< beyond the paper: 0..1, (score − threshold)/threshold clamped
  /// 0..1, what an animation chain takes: the paper gives the wrinkle detectors (AU 2,
  /// 4, 6, 9, 12) a bivalent output, so `state`; for the mouth AUs (16, 20, 26) it derives
  /// "values of the level" from the mouth's measured size, so `intensity`.
  float activation = 0;
};

enum class TrackStatus : uint32_t {
  Tracked = 1,     ///< eyes found, everything measured
  Searching,       ///< no templates yet; the cascades found no face with two eyes
  Lost,            ///< templates exist but no acceptable eye pair this frame
  BadFrame,        ///< empty or not CV_8UC3
};

struct StageTimings {  ///< microseconds spent in each stage this frame
  /// cold_start_us: the cascades and the searches over their faces (a cold start, a
  /// recovery or a recheck); eyes_us includes it on a recovery or recheck frame.
  double cold_start_us = 0, eyes_us = 0, skin_us = 0, head_us = 0, pose_us = 0, mouth_us = 0,
         wrinkles_us = 0, total_us = 0;
};

struct Observation {
  bool found = false;
  TrackStatus status = TrackStatus::Searching;
  uint64_t timestamp_ns = 0;        ///< as passed to track()
  /// Reported eye centres: the irises moved TrackerConfig::eye_opening_offset_per_es down
  /// (the eye opening's centre, what a landmark tracker reports).
  cv::Point2d left_eye_px;          ///< subject's own left eye (image right)
  cv::Point2d right_eye_px;
  /// The tracked iris centres: what the templates are matched on and cut at, and what the
  /// bridge, regions and pose measure from. Equal to left/right_eye_px when the offset is 0.
  cv::Point2d left_iris_px, right_iris_px;
  /// Where the templates matched, before the per-frame refinement moved them onto the
  /// irises (equal to the irises with `refine_eyes_every_frame` off).
  cv::Point2d left_match_px, right_match_px;
  double eye_separation_px = 0;
  HeadSides head_sides;             ///< LH = left_x_px (image left), RH = right_x_px
  cv::Point2d bridge_of_nose_px;    ///< BN: midpoint of the eyes
  cv::Point2d nose_px;              ///< the tracked nose point (PoseMethod::Points), when nose_found
  bool nose_found = false;
  double yaw_rad = 0, pitch_rad = 0, roll_rad = 0;  ///< MPEG-4 signs (pose.h)
  HeadRotationFaps faps;            ///< FAP 48/49/50 in 1e-5 rad
  double mouth_width = 0, mouth_height = 0;  ///< relative to the eye separation
  bool mouth_open = false;
  cv::Rect mouth_bounds_px;
  FaceRegions regions;
  std::array<AuReading, kActionUnitCount> aus{};  ///< AU 2,4,6,9,12,16,20,26
  float confidence = 0;             ///< 0..1: mean template match quality of the pair, 0 when not found
  bool cold_started = false;        ///< this frame ran the cascades
  /// What the cascades found this frame, the eye centres moved by the locator the config
  /// names (TrackerConfig::eye_centres at cold start, recovery_eye_centres after a loss);
  /// nullopt when they did not run or found no face.
  std::optional<CascadeFace> cascade_face;
  bool templates_cut = false;       ///< this frame's cold start cut the templates (FaceTracker::template_centres())
  /// This frame's recheck (TrackerConfig::recheck_every_frames) moved the pair; cascade_face
  /// is the face it was found in.
  bool rechecked = false;
  StageTimings timings;
  BrowReading brows;                ///< BrowCue::Position's reading (measured = false otherwise)
  cv::Mat mouth_outline;            ///< Fig. 7 outline over regions.mouth (CV_8UC1), may be empty
  LipCorners lip_corners;           ///< the mouth corners, read only with Au12Source::LipCorners (AU12 is read from them)
  const AuReading& au(ActionUnit a) const { return aus[au_index(a)]; }
};

/// What to do when the eyes are lost.
enum class Recovery : uint32_t {
  WidenWindow = 1,  ///< the paper's: search the templates over a growing window, then the frame
  Cascade,          ///< beyond the paper: after `cascade_after_lost` frames re-find the face with the cascades
};

/// Which face Recovery::Cascade matches the actor's templates on when the cascades find
/// more than one (a second presenter, a crowd behind the actor).
enum class RecoveryFace : uint32_t {
  Largest = 1,  ///< the largest face with eyes (what the cold start takes)
  Actor,        ///< every face, keeping the one whose eye pair the actor's templates score best
};

/// How eye centres are placed (cold start and, with `refine_eyes_every_frame`, each frame).
enum class EyeCentres : uint32_t {
  Darkest = 1,  ///< the darkest point of the grey image blurred at iris scale (refine_eye_centre)
  Gradient,     ///< the gradient-voting iris centre (locate_eye_centre), reaching below brows
};

/// What the reported eye centres (Observation::left_eye_px/right_eye_px) start from,
/// before eye_opening_along and eye_opening_offset_per_es move them.
enum class EyeReport : uint32_t {
  Iris = 1,  ///< the refined iris centres
  /// The templates' match before the refinement: where the eye patch cut at the cold
  /// start fits best. The refinement cannot pull it onto a glasses' rim or a drawn dot
  /// (facemesh's clip), but it keeps any offset the cut had and the template's slips.
  Match,
  Mean,      ///< the midpoint of the two
};

/// How AU26's 0/1 state is decided.
enum class MouthOpen : uint32_t {
  Fixed = 1,    ///< height ≥ MouthThresholds::jaw_drop_height, frame by frame
  Calibrated,   ///< per-actor thresholds from the neutral frame (calibrate_mouth), with hysteresis
};

/// Which closed-mouth height MouthOpen::Calibrated's thresholds are derived from, when the
/// tracker calibrates itself (no actor profile with a mouth calibration: a profile's, or an
/// operator's edit of it, is never revised).
enum class MouthNeutral : uint32_t {
  First = 1,  ///< the first tracked frame's height, taken as closed (issue 12 sessions 2–11)
  /// The lowest height seen so far (issue 12 session 12, the default): a mouth cannot be
  /// more closed than closed, so a frame below the neutral height shows that the first
  /// frame's mouth was open (an actor talking when tracking starts), and the thresholds are
  /// derived again, by the same rule, from that frame's height. It only ever lowers them,
  /// never below MouthCalibrationRule::min_open.
  Lowest,
};

/// Which head-pose estimate fills yaw/pitch and FAPs 48–50 (roll is the eye line in both).
enum class PoseMethod : uint32_t {
  Paper = 1,    ///< the paper's formulas (pose.h estimate_pose)
  Points,       ///< cv::solvePnP of eyes + nose against the neutral frame (pose.h PointPose)
  PointsPitch,  ///< pitch from the points (translation is not rotation), yaw from the paper's head sides; the default until session 9
  /// Pitch from the points; yaw the mean of the paper's and the points', each divided by
  /// its gain (tracker° per reference°) on the tune clip cap12 (`fused_*` below), so FAP 49
  /// has the head's amplitude there. Not the default (docs/tracker.md).
  Fused,
  /// Pitch from the points; yaw from the paper's δ read by the cylinder model (pose.h
  /// cylinder_yaw_rad: the head sides are skin edges that turn with the head), zero at the
  /// neutral frame (issue 12, session 9). The default.
  Cylinder,
};

/// What AU12 (lip-corner pull) is read from.
enum class Au12Source : uint32_t {
  /// Beyond the paper (issue 12 session 11, the default): the mouth corners' distance
  /// (mouth.h find_lip_corners) fed to the paper's adaptive detector, t(0) = the neutral
  /// frame's distance + `lip_corner_pull_es`, c = that margin. AU6 keeps the crow's-feet
  /// score, so the two are read from different cues.
  LipCorners = 1,
  /// The paper's: the crow's-feet wrinkle score, the same score as AU6's, so the two fire
  /// together (paper §3.1).
  CrowsFeet,
};

/// What AU2 (brows raised) and AU4 (brows lowered) are read from.
enum class BrowCue : uint32_t {
  Wrinkles = 1,  ///< the paper's: forehead and glabella wrinkle scores (wrinkles.h)
  Position,      ///< beyond the paper: the brows' height above the irises (brows.h)
};

struct TrackerConfig {
  std::string cascade_dir = "/usr/share/opencv4/haarcascades";
  double canonical_es_px = 40.0;     ///< working eye separation for matching and wrinkles
  double template_width_per_es = 0.6, template_height_per_es = 0.4;
  double window_half_width_per_es = 0.45;   ///< search window around each last eye
  double window_half_height_per_es = 0.3;
  bool multi_scale = false;          ///< also match at ×0.95 and ×1.05 of the current scale
  bool subpixel = false;             ///< beyond the paper: parabolic sub-pixel peaks
  /// Recovery::Cascade since issue 12 session 4: with face_box_eyes it re-finds an actor
  /// who turned away and back on the validation clip facemesh (face found 81.8 → 91.7 %),
  /// where the paper's widening window matched nothing for ~27 frames; no change on the
  /// other clips (docs/tracker.md). WidenWindow is the paper's.
  Recovery recovery = Recovery::Cascade;
  int cascade_after_lost = 3;
  /// Beyond the paper (issue 12 session 14, `brow_check=0|1`): after a tracked frame's pair
  /// is chosen, the actor's templates are searched again in a band centred
  /// `brow_check_down_per_es` below it (across the eye line, ±`brow_check_half_per_es` each
  /// way), scored against the same last pair; a pair found there, both eyes more than half
  /// the band's offset lower, with a higher score replaces the chosen one. Eyes squeezed shut
  /// send the templates to the brows, and when they open the eyes lie beyond the window's
  /// ±0.3 ES (facefilter's video, frames 33–39). 0.4 ES is where a brow sits over an eye,
  /// not a fitted value. Costs a second, smaller eye search per tracked frame.
  bool brow_check = true;
  double brow_check_down_per_es = 0.4, brow_check_half_per_es = 0.2;
  /// Beyond the paper (issue 12 session 15, `neutral_scale=<factor>`, 0 = off): once the
  /// neutral head is known, no eye pair is accepted whose separation is more than this
  /// factor from the neutral one (PairScoring::min/max_separation_px), in tracking and
  /// recovery alike. The per-frame limit (PairScoring::max_separation_change, 35 %) alone
  /// lets a pair that has slid off the eyes creep frame after frame to any scale: on the
  /// gaze-detection clip the templates left the eyes in a sideways glance and settled on
  /// the curtain at 2.6× the neutral separation for 700 frames. 2 = the actor's distance
  /// to the camera halved or doubled; the tune clip cap12's own range is 0.68–1.35×.
  double neutral_scale_limit = 2.0;
  /// Beyond the paper (issue 12 session 15, `recheck=<frames>`, 0 = off): every this many
  /// tracked frames the face cascade looks at the whole frame, and the actor's templates
  /// are searched over the upper part of each face it sees (the recovery's search,
  /// RecoveryFace::Actor's, at the scale of the face box's proportions, level). That pair
  /// replaces the followed one when its mean match quality is more than
  /// `recheck_quality_margin` higher and one of its eyes lies more than
  /// `recheck_moved_per_es` from the followed pair's. A pair that slid off the
  /// eyes onto something eye-like (a curtain, hair, one eye onto its brow) otherwise stays
  /// there as long as it matches above min_quality: the window it follows holds nothing
  /// better, and only a loss starts a recovery. Nothing changes when no face is seen (a
  /// turned head the cascade misses). 25 = once a second at 25 fps; the cost is one
  /// face-cascade pass and one template search per face (docs/performance.md).
  int recheck_every_frames = 25;
  /// The margin, read off the tune clips with the whole templates (before
  /// recheck_iris_band): a pair off the eyes matched 0.19–0.38 below the eyes the recheck
  /// found (gaze-detection), while a switch gaining 0.08 moved facefilter's video from one
  /// squeezed-eye pair to a worse one (docs/tracker.md "The recheck and the neutral-scale
  /// bound"). The masked scores kept it: no clip but gaze-detection changed.
  double recheck_moved_per_es = 0.2, recheck_quality_margin = 0.1;
  /// `recheck_iris_band=<ES>` (0 = the whole templates): the recheck scores both sides, the
  /// followed pair (its best match just around it) and the faces' pairs, with the templates
  /// matched without a vertical band of ± this many ES about their centre
  /// (EyeSearch::iris_band_per_es), the iris's path as the gaze moves. On a sideways glance
  /// iris-cut templates match the real eyes worse than a curtain (gaze-detection's clip,
  /// 0.49 against 0.55); without the band the lids and corners still match (0.84 against
  /// 0.64). Only the recheck: masking every search lost on the validation clips
  /// (docs/tracker.md "The recheck and the neutral-scale bound").
  double recheck_iris_band_per_es = 0.15;
  /// `recovery_face=largest|actor`. With one face in shot both are the same search.
  RecoveryFace recovery_face = RecoveryFace::Actor;
  /// The locator Recovery::Cascade moves the cascades' eyes with (cascade eyes and the
  /// face-box fallback alike); only their separation (the matching's scale) is used there,
  /// the actor's templates then find the eyes. Darkest was a hard-coded leftover until issue
  /// 12 session 6, made explicit then because it won every cell of facemesh, the only
  /// clip where recovery finds the face through the face-box fallback (eye median 0.076 →
  /// 0.074 ES, p95 0.183 → 0.167, pitch r 0.03 → 0.39 against `gradient`, which follows
  /// `eye_centres`' default; docs/tracker.md). `recovery_eye_centres=darkest|gradient`.
  EyeCentres recovery_eye_centres = EyeCentres::Darkest;
  double min_quality = 0.45;         ///< per-eye minimum normalised correlation
  PairScoring scoring{};
  double min_pair_score = 0.2;
  HeadSideScan head_scan{};
  double skin_luma_weight = 0.25;
  MouthThresholds mouth{};
  double wrinkle_c_per_neutral = 0.15;  ///< c = this × the neutral frame's score
  double wrinkle_beta = 0.95;
  std::size_t wrinkle_interval_frames = 100;
  bool normalise_illumination = false;  ///< beyond the paper, before the wrinkle detectors (`wrinkle_illum=0|1`)
  /// AU2/AU4's cue (`brows=wrinkles|position`).
  BrowCue brow_cue = BrowCue::Wrinkles;
  BrowSearch brow_search{};
  BrowRule brow_rule{};
  EyeCentres eye_centres = EyeCentres::Gradient;
  /// Beyond the paper (issue 12): when the eye cascades find no eyes in any face (squeezed
  /// eyes, glasses, a mesh drawn over them), place them by the largest face box's
  /// proportions and the iris locator the config names (CascadeEyeDetector::detect):
  /// `eye_centres` at cold start, `recovery_eye_centres` in Recovery::Cascade. Default since it won face found on the validation
  /// clip facemesh (11.6 → 81.8 %) and changed nothing where the eye cascades work
  /// (docs/tracker.md); `false` = the paper's cold start.
  bool face_box_eyes = true;
  bool refine_eyes_every_frame = true;  ///< move each matched eye onto the iris centre
  /// The per-frame search (small: templates are centred), sub-pixel: it took cap12's roll
  /// error from 0.57° to 0.47° and won roll on every validation clip (docs/tracker.md).
  EyeCentreSearch eye_refine{0.08, 0.06, 0.06, 60, true};
  /// Cylinder since issue 12 session 9: its pitch is the points' (PointsPitch's, which won
  /// pitch on the validation clips; gain 1.4–2.3× the reference's, so the avatar's pitch is
  /// exaggerated), its yaw the paper's δ read by the cylinder model, gain 0.06 → 0.30 mean on
  /// the validation clips and 0.12 → 0.98 on cap12 against the paper's ~0.1 of the turn, mean
  /// validation r 0.26 → 0.28 (docs/tracker.md). `pose=points_pitch` is the earlier default
  /// (yaw from the paper's formula), `pose=paper` the paper's method.
  PoseMethod pose = PoseMethod::Cylinder;
  /// Reported eye centre (Observation::left_eye_px/right_eye_px) = the tracked iris centre
  /// moved this many ES down, perpendicular to the eye line: the eye opening's centre (what
  /// a landmark tracker calls the eye centre) lies below the iris's, whose top the upper lid
  /// covers. 0.02 was read off the tune clip cap12 (iris 0.030 ES above the reference's
  /// centre there) and kept because it won on the validation clips (docs/tracker.md).
  /// Matching, refinement and every later stage (bridge, regions, pose) keep working on
  /// the iris; only the reported centres move, after them. 0 = the paper's (the iris).
  double eye_opening_offset_per_es = 0.02;
  /// Beyond the paper (issue 12 session 5): the reported centres are also moved along the
  /// eye line onto the centre of the eye opening (eye_opening_shift(), the actor's skin
  /// model), which does not move with gaze as the iris does. Like the offset above, only
  /// the reported centres move. `eye_opening=0|1`.
  bool eye_opening_along = false;
  /// Beyond the paper (issue 12 session 6, not default: mixed on the validation clips,
  /// docs/tracker.md). Like the two above, only the reported centres change: every
  /// measurement keeps the irises. `eye_report=iris|match|mean`.
  EyeReport eye_report = EyeReport::Iris;
  EyeOpeningSearch eye_opening{};
  /// The nose point of PoseMethod::Points: a template cut on the neutral frame this far
  /// below the bridge (perpendicular to the eye line), matched each frame within ±0.2 ×
  /// ±0.15 ES of where it was; below `nose_min_quality` the last pose is held.
  double nose_offset_per_es = 0.55;
  double nose_width_per_es = 0.5, nose_height_per_es = 0.4;
  double nose_min_quality = 0.5;
  double nose_depth_per_es = 0.3;  ///< the model's nose in front of the eyes (pose.h PointPose)
  /// PoseMethod::Fused: yaw = w·paper/g_paper + (1 − w)·points/g_points, clamped to ±90°.
  double fused_paper_yaw_gain = 0.11, fused_points_yaw_gain = 0.75, fused_paper_weight = 0.5;
  /// Beyond the paper (issue 12 session 13): the eye templates are cut level in the eye
  /// line's frame and each frame's search is turned by the last frame's eye line, so a
  /// rolled head meets its templates level and the pair's slope is scored from the last
  /// line, not from the image's horizontal (which pulled the roll towards 0). false = the
  /// paper's upright templates and level pair scoring. `eye_roll_follow=0|1`.
  bool eye_roll_follow = true;
  MouthOpen mouth_open = MouthOpen::Calibrated;
  MouthCalibrationRule mouth_calibration{};
  /// Since issue 12 session 12: AU26 F1 against the reference's lips-apart on the validation
  /// clips whose first frame's mouth is open (docs/tracker.md). `mouth_neutral=first|lowest`.
  MouthNeutral mouth_neutral = MouthNeutral::Lowest;
  /// Lip-corners AU12 since issue 12 session 11: AU12 F1 against the reference's corner
  /// proxy 0.09 → 0.29 mean over the four validation clips with positives, AU6 no longer a copy
  /// of it (docs/tracker.md). `au12=corners|crows`.
  Au12Source au12_source = Au12Source::LipCorners;
  LipCornerSearch lip_corners{};
  /// The corners' widening that counts as AU12, ES: set a priori to the reference's own
  /// lip-corner-pull proxy (bench/tracker/reference measures.h AuProxyRule::corner_pull),
  /// not fitted. The adaptive detector's c. `lip_corner_pull` = <ES>.
  double lip_corner_pull_es = 0.06;
};

/// Sets one TrackerConfig field by name from text, for command lines and tools:
/// `eye_centres` = darkest|gradient, `face_box_eyes` = 0|1, `eye_refine` = 0|1, `eye_subpixel` = 0|1 (the per-frame
/// refinement's EyeCentreSearch::subpixel), `pose` = paper|points|points_pitch|fused|cylinder,
/// `recovery` = widen|cascade, `recovery_eye_centres` = darkest|gradient, `recovery_face` = largest|actor, `recheck` = <frames> (0 = off), `recheck_iris_band` = <ES> (0 … 0.3, 0 = whole templates), `brow_check` = 0|1, `neutral_scale` = <factor> (0 = off, else ≥ 1), `mouth_open` = fixed|calibrated, `mouth_neutral` = first|lowest, `mouth_margin` = <ES>,
/// `nose_depth` = <ES>, `eye_offset` = <ES>, `eye_opening` = 0|1, `eye_report` = iris|match|mean, `eye_refine_reach` = <ES> (the
/// per-frame refinement's reach across the eye line, ±0.75× that up and down; 0 < r ≤ 0.5),
/// `eye_refine_down` = <ES> (its reach below the matched eye alone, 0…0.5), `eye_roll_follow` = 0|1, `au12` = corners|crows,
/// `lip_corner_pull` = <ES> (0 < p < 1), `brows` = wrinkles|position, `wrinkle_illum` = 0|1
/// (normalise_illumination). Throws faceover::Error naming the key or the value.
void set_option(TrackerConfig& config, const std::string& key, const std::string& value);

/// The actor's eye templates cut from `bgr` centred on the two irises (frame pixels), at
/// `config`'s canonical eye separation and template size: the one cut shared by the cold
/// start and every recut (the studio's template move, ui/src/tracking_session.cpp). Pass
/// iris centres (Observation::left_iris_px, FaceTracker::template_centres()), never the
/// reported centres, which sit eye_opening_offset_per_es below them. Invalid templates
/// when a patch would leave the frame.
EyeTemplates cut_actor_templates(const cv::Mat& bgr, cv::Point2d left_iris_px, cv::Point2d right_iris_px,
                                 const TrackerConfig& config);

/// Two iris centres in frame pixels.
struct IrisPair {
  cv::Point2d left_px, right_px;  ///< subject's left (image right), subject's right
};

/// PoseMethod::Fused's yaw from the paper's and the point pose's (radians, MPEG-4 sign).
double fused_yaw_rad(double paper_yaw_rad, double points_yaw_rad, const TrackerConfig& config);

class FaceTracker {
 public:
  /// Throws faceover::Error when the cascades cannot be loaded or the profile's
  /// templates are invalid.
  explicit FaceTracker(TrackerConfig config = {}, std::optional<ActorProfile> profile = {});

  /// One frame. Never throws for a bad frame: found = false, status BadFrame.
  Observation track(const cv::Mat& bgr, uint64_t timestamp_ns);

  /// The paper's Fig. 8 feedback: eyes, head sides, the six regions, the mouth outline
  /// and an icon per active AU, drawn over `bgr_inout` (CV_8UC3, the frame that was
  /// tracked). Does nothing for other image types.
  void draw_feedback(cv::Mat& bgr_inout, const Observation& obs) const;

  /// NES of the neutral head (0 before the first tracked frame).
  double neutral_eye_separation_px() const { return neutral_.eye_separation_px; }
  const NeutralHead& neutral() const { return neutral_; }
  bool has_templates() const { return templates_.valid(); }
  /// Where this tracker's cold start cut its templates (on the frame whose Observation has
  /// templates_cut); nullopt when the templates came from a profile. Recutting there with
  /// cut_actor_templates gives the same templates.
  const std::optional<IrisPair>& template_centres() const { return template_centres_; }
  /// The profile learnt so far (templates, neutral head, skin, current thresholds).
  ActorProfile profile() const;
  const TrackerConfig& config() const { return config_; }

 private:
  bool locate_eyes(const cv::Mat& bgr, Observation& obs);
  bool cold_start(const cv::Mat& bgr, Observation& obs);
  /// The cascades, their eyes moved by `locator` (eye_centres at cold start,
  /// recovery_eye_centres after a loss); sets obs.cold_started and obs.cascade_face.
  std::optional<CascadeFace> find_face(const cv::Mat& bgr, EyeCentres locator, Observation& obs);
  /// Every face the cascades find (CascadeEyeDetector::detect_all), largest first; sets
  /// obs.cold_started and obs.cascade_face (the largest, until a pair chooses another).
  std::vector<CascadeFace> find_faces(const cv::Mat& bgr, EyeCentres locator, Observation& obs);
  /// The best-scoring eye pair of the actor's templates within `window` (clipped to the
  /// frame), matched at the scale of `es_guess` (and around it with multi_scale, wider when
  /// `lost_search`), the search turned by `angle_rad`, the templates' iris band left out
  /// with `iris_band_per_es` > 0 (EyeSearch's; the recheck's); nullopt when nothing pairs.
  std::optional<EyePair> search_pair(const cv::Mat& bgr, cv::Rect window, double es_guess, double max_change,
                                     bool lost_search, double angle_rad, double iris_band_per_es = 0);
  /// TrackerConfig::brow_check: the pair search_pair() finds in the band below `chosen`
  /// with the same last pair, when it scores better and both its eyes are lower; nullopt
  /// otherwise (`chosen` stands).
  std::optional<EyePair> pair_under(const cv::Mat& bgr, const EyePair& chosen, double es_guess, bool lost_search,
                                    double angle_rad);
  /// The best pair of the actor's templates over the upper part of each face (the
  /// recovery's search; `iris_band_per_es` as EyeSearch's); sets obs.cascade_face to the
  /// face it lies in.
  std::optional<EyePair> pair_in_faces(const cv::Mat& bgr, const std::vector<CascadeFace>& faces, Observation& obs,
                                       double iris_band_per_es = 0);
  /// TrackerConfig::recheck_every_frames: the pair the templates match better in the faces
  /// the cascade sees, with an eye elsewhere (sets obs.rechecked); nullopt otherwise.
  std::optional<EyePair> recheck(const cv::Mat& bgr, const EyePair& followed, Observation& obs);
  void measure(const cv::Mat& bgr, Observation& obs);
  /// Au12Source::LipCorners: AU12 from obs.lip_corners through au12_corners_.
  void read_au12_from_corners(Observation& obs);

  TrackerConfig config_;
  std::optional<CascadeEyeDetector> cascades_;
  EyeTemplates templates_;
  std::optional<IrisPair> template_centres_;
  SkinModel skin_;
  NeutralHead neutral_;
  void point_pose(const cv::Mat& bgr, Observation& obs);

  std::array<WrinkleDetector, kWrinkleDetectorCount> wrinkles_{};
  BrowTracker brows_;
  cv::Mat nose_template_;           ///< CV_8UC1 at the canonical scale, cut on the neutral frame
  PointPose point_pose_;
  cv::Point2d nose_offset_es_;      ///< last nose position in the eye frame (along, across), ES
  std::optional<HeadPose> last_point_pose_;
  MouthCalibration mouth_cal_;
  bool mouth_cal_own_ = false;      ///< mouth_cal_ is this tracker's own (not a profile's): MouthNeutral::Lowest may lower it
  Hysteresis au26_;
  LipCornerCalibration lip_cal_;
  WrinkleDetector au12_corners_;
  bool au12_on_ = false;            ///< the corners' AU12 state, held over frames the corners are not read
  std::optional<std::array<DetectorState, kWrinkleDetectorCount>> profile_detectors_;
  bool have_last_ = false;
  cv::Point2d last_left_, last_right_;
  int lost_frames_ = 0;
  int frames_since_recheck_ = 0;
};

}  // namespace faceover::tracker
