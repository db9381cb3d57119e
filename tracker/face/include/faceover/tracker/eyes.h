// faceover/tracker/eyes.h — eyes by template matching and pair scoring (Prometheus §3.1),
// and the cold start that finds a face and its eyes with OpenCV's Haar cascades.
//
// All matching happens at a canonical working scale: the search window is resized so
// that the current eye separation becomes `EyeTemplates::eye_separation_px` (the
// separation the templates were cut at). The cost of a frame therefore does not grow
// with the camera's resolution, and the actor's templates keep fitting when the actor
// moves towards or away from the camera (see docs/tracker.md, "scale").
//
// Coordinates are image pixels (x right, y down). "Left" is the subject's own left eye,
// on the image's right.
// Threading: free functions are reentrant; a CascadeEyeDetector is not thread-safe
// (cv::CascadeClassifier keeps state); use one per thread.
// Errors: CascadeEyeDetector's constructor throws faceover::Error naming a cascade file
// it cannot load. Matching functions never throw on odd input; they return no candidates.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "faceover/tracker/skin.h"

namespace faceover::tracker {

/// The actor's eye templates: 8-bit grey patches centred on each eye, cut from a
/// frame resized so that the eyes were `eye_separation_px` apart.
struct EyeTemplates {
  cv::Mat left;                 ///< CV_8UC1, subject's left eye
  cv::Mat right;                ///< CV_8UC1, subject's right eye
  double eye_separation_px = 0; ///< canonical working eye separation the patches were cut at
  bool valid() const {
    return !left.empty() && !right.empty() && left.type() == CV_8UC1 && right.type() == CV_8UC1 &&
           eye_separation_px > 0;
  }
};

/// Cuts templates centred on the two eyes of a BGR frame. The frame is resized so the
/// eyes lie `canonical_es_px` apart; each patch is `width_per_es × height_per_es` eye
/// separations. Returns invalid templates when a patch would leave the frame.
/// `level`: cut each patch in the eye line's frame (rotated by the line's angle, so the
/// templates hold the eyes level whatever the head's roll at the cut; beyond the paper,
/// TrackerConfig::eye_roll_follow); false cuts them upright in the image.
EyeTemplates cut_eye_templates(const cv::Mat& bgr, cv::Point2d left_eye_px, cv::Point2d right_eye_px,
                               double canonical_es_px = 40.0, double width_per_es = 0.6,
                               double height_per_es = 0.4, bool level = false);

/// The angle of the eye line from the subject's right eye to the left one, in the image
/// (rad, y down: positive when the line falls to the image's right). The angle cut_patch,
/// EyeSearch::angle_rad and PairScoring::expected_angle_rad take; the MPEG-4 roll
/// (pose.h roll_rad) is its negative.
double eye_line_angle_rad(cv::Point2d left_eye_px, cv::Point2d right_eye_px);

/// One grey patch `size` (working pixels) centred on `centre_px` of a BGR frame resized
/// by `scale` and turned by `angle_rad` (the patch's x axis along (cos, sin) of the angle
/// in the image, y down: a positive angle is a line falling to the image's right); empty
/// when the patch would leave the frame. The eye templates and the nose template
/// (pose.h) are cut with it.
cv::Mat cut_patch(const cv::Mat& bgr, cv::Point2d centre_px, double scale, cv::Size size, double angle_rad = 0);

/// The vertex of the parabola through three equally spaced samples (a, b, c) of a peak at
/// b, as an offset from b in samples, clamped to ±0.5; 0 when they are collinear.
double parabolic_offset(float a, float b, float c);

/// One template match: centre in source pixels and its normalised correlation (−1..1).
struct EyeCandidate {
  cv::Point2d centre_px;
  double quality = 0;
};

/// Up to `max_count` local maxima of a TM_CCOEFF_NORMED response above `min_quality`,
/// best first, at least `min_separation` response pixels apart. Peak positions are
/// refined to sub-pixel by a parabola through the neighbours when `subpixel` is true.
/// Positions are in response coordinates (top-left of the template placement).
std::vector<EyeCandidate> response_peaks(const cv::Mat& response, int max_count, double min_quality,
                                         int min_separation, bool subpixel);

/// Weights and expectations of the paper's pair score.
struct PairScoring {
  double expected_separation_px = 40;  ///< usually the last (or neutral) eye separation
  double quality_weight = 1.0;         ///< × mean of the two match qualities
  double distance_weight = 1.0;        ///< × |d − expected| / expected
  double horizontal_weight = 1.5;      ///< × |dy| / d   (0 when the eyes lie level)
  double skin_weight = 0.5;            ///< × skin fraction between the eyes (the nose)
  double max_separation_change = 0.35; ///< pairs with |d − expected|/expected above are rejected
  double max_slope = 0.5;              ///< pairs with |dy|/|dx| above are rejected
  /// Absolute bounds on the pair's separation (px; 0 = none), whatever the expected one:
  /// TrackerConfig::neutral_scale_limit sets them about the neutral head's, so that a pair
  /// allowed max_separation_change frame after frame cannot creep to a scale no actor's
  /// face takes.
  double min_separation_px = 0, max_separation_px = 0;
  /// The eye line's expected angle (rad, as cut_patch): the horizontal term and the slope
  /// test read a pair's angle from it, and the subject's left eye must lie ahead along
  /// it. 0 = the paper's level line; TrackerConfig::eye_roll_follow passes the last one.
  double expected_angle_rad = 0;
};

/// The score of one pair, or nullopt when the pair is impossible (left not to the
/// image right of right, separation or slope out of bounds).
/// `skin_between` is the skin fraction of the strip joining the two centres (0..1).
std::optional<double> score_pair(const EyeCandidate& left, const EyeCandidate& right, double skin_between,
                                 const PairScoring& scoring);

/// The best pair found.
struct EyePair {
  EyeCandidate left, right;
  double score = 0;
};

/// The skin fraction of the strip between two eye centres (height 0.2 × their distance,
/// from 0.25 to 0.75 of the way), the paper's "skin-coloured pixels between matches".
double skin_between_eyes(const cv::Mat& bgr, const SkinModel& skin, cv::Point2d left_px, cv::Point2d right_px);

/// The strip skin_between_eyes() looks at, in frame pixels.
cv::Rect skin_strip_between(cv::Point2d left_px, cv::Point2d right_px);

/// The same from a precomputed 8-bit skin mask (255 = skin) whose top-left pixel is at
/// `mask_origin_px` in the frame; strip pixels outside the mask count as not skin.
double skin_between_eyes(const cv::Mat& skin_mask, cv::Point mask_origin_px, cv::Point2d left_px, cv::Point2d right_px);

/// Scores every left × right candidate pair and returns the best, if any is possible.
/// `skin_between(left, right)` gives the skin fraction between two centres.
std::optional<EyePair> best_pair(const std::vector<EyeCandidate>& lefts, const std::vector<EyeCandidate>& rights,
                                 const std::function<double(cv::Point2d, cv::Point2d)>& skin_between,
                                 const PairScoring& scoring);

/// Search parameters for one frame.
struct EyeSearch {
  cv::Rect window_px;          ///< where to look, source pixels (clipped to the frame)
  double scale = 1.0;          ///< working scale: resize factor applied to the window
  int candidates_per_eye = 4;
  double min_quality = 0.45;
  bool subpixel = false;
  /// Beyond the paper (TrackerConfig::eye_roll_follow): the window is searched turned by
  /// this angle about its centre (as cut_patch), so templates cut level meet an eye line
  /// at this angle level. The searched area is the window's size, turned; 0 = upright.
  double angle_rad = 0;
  /// Beyond the paper (TrackerConfig::recheck_iris_band_per_es): > 0 leaves a vertical band
  /// of ± this many of the templates' eye separations about each template's centre out of
  /// the match (cv::matchTemplate's mask), so what is matched is the lids and corners, which
  /// do not move with gaze, and not the iris, which does. 0 = the whole template.
  double iris_band_per_es = 0;
};

/// Matches both templates inside `search.window_px` resized by `search.scale`, and
/// returns candidates in source pixels (left-eye template → lefts, right → rights).
void match_eyes(const cv::Mat& bgr, const EyeTemplates& templates, const EyeSearch& search,
                std::vector<EyeCandidate>& lefts, std::vector<EyeCandidate>& rights);

/// The best match of one grey template inside `window_px` resized by `scale`: its centre
/// in source pixels and its normalised correlation; nullopt when the window is smaller
/// than the template or leaves nothing of the frame.
std::optional<EyeCandidate> match_patch(const cv::Mat& bgr, const cv::Mat& templ, cv::Rect window_px, double scale);

/// Moves a rough eye centre (e.g. a cascade box centre) to the darkest point, the iris,
/// of the grey image blurred at iris scale (σ = 0.05 ES), searched within ±`reach_per_es`
/// eye separations. Returns `centre_px` unchanged when the window leaves the frame.
cv::Point2d refine_eye_centre(const cv::Mat& bgr, cv::Point2d centre_px, double eye_separation_px,
                              double reach_per_es = 0.15);

/// Where locate_eye_centre() looks, in eye separations around the rough centre.
struct EyeCentreSearch {
  double half_width_per_es = 0.15;  ///< candidates within ±this horizontally
  double up_per_es = 0.1;           ///< … this far up
  double down_per_es = 0.1;         ///< … and this far down
  double working_es_px = 60;        ///< the window is resized so that ES becomes this
  /// Refine the best candidate to sub-pixel by a parabola through its neighbours' scores
  /// (a candidate on the window's edge keeps that axis whole).
  bool subpixel = false;
};

/// The centre of the iris (the pupil) near `rough_px` by the gradient method of Timm &
/// Barth (2011): the point c that maximises the mean over strong gradients g_i at x_i of
/// max(0, d_i·g_i)², d_i the unit vector from c to x_i, weighted by the darkness at c
/// (255 − blurred grey). A circular dark disc on a brighter surround scores highest at
/// its centre; a brow (a band) scores lower, a bright pixel lower still. Computed on the
/// window resized to `working_es_px`; cv::Sobel and cv::GaussianBlur do the filtering.
/// Returns `rough_px` when the window leaves the frame or has no gradient.
cv::Point2d locate_eye_centre(const cv::Mat& bgr, cv::Point2d rough_px, double eye_separation_px,
                              const EyeCentreSearch& search = {});

/// A band of pixels resampled in the eye line's frame, so that roll does not change what
/// its rows and columns mean: the one sampling the eye-opening search (below), the brows
/// (brows.h) and the mouth corners (mouth.h) share. Band pixel (u, v) reads the frame at
///   anchor_px + (along·(u − anchor_band.x) + across()·(v − anchor_band.y)) / scale,
/// `along` the unit eye line (towards the subject's left eye: image right at roll 0),
/// across() it turned a quarter (image down at roll 0), `scale` band pixels per frame
/// pixel. A value; nothing throws.
struct EyeLineBand {
  cv::Point2d anchor_px;    ///< the frame point band pixel `anchor_band` reads
  cv::Point2d along{1, 0};  ///< unit
  double scale = 1;         ///< band pixels per frame pixel, > 0
  cv::Point2d anchor_band;  ///< band pixel (u, v), may be fractional
  cv::Size size;            ///< band pixels

  cv::Point2d across() const { return {-along.y, along.x}; }
  /// The frame point band pixel `uv` reads.
  cv::Point2d to_frame(cv::Point2d uv) const;
  /// Whether the band's four corner pixels lie inside a frame of `frame` pixels: where a
  /// caller must not read a replicated border as image content.
  bool inside(cv::Size frame) const;
  /// The frame pixels the band reads (the bounding box of its extent, one pixel wider each
  /// side), clipped to the frame: what a caller converts (to grey, say) before resample().
  cv::Rect source_rect(cv::Size frame) const;
  /// The band, bilinear (cv::warpAffine), border replicated, of `src`'s type. `src` is the
  /// frame, or the part of it whose top-left pixel is `src_origin_px` (source_rect()).
  cv::Mat resample(const cv::Mat& src, cv::Point src_origin_px = {}) const;
};

/// Where eye_opening_shift() looks, in eye separations, in the eye line's frame.
struct EyeOpeningSearch {
  double half_length_per_es = 0.42;  ///< along the eye line each side of the iris: half an opening (~0.25 ES) + gaze
  double half_height_per_es = 0.05;  ///< across it: a band through the iris, inside the lids
  double threshold_half_height_per_es = 0.15;  ///< the taller band the skin split is read on
  double working_es_px = 60;         ///< the band is resampled so that ES becomes this
  double min_length_per_es = 0.2;    ///< a shorter opening is the iris alone: no shift
  double max_shift_per_es = 0.1;     ///< the iris's reach inside the opening (gaze)
  int min_column_px = 1;             ///< non-skin pixels a column needs to be opening
  /// conjugate_gaze_shift(): the two eyes' shifts may differ by at most this.
  double max_disagreement_per_es = 0.05;
};

/// Beyond the paper (issue 12 session 5): how far the centre of the eye *opening* lies
/// from the iris along the eye line, in ES (positive = along `along_unit`). The opening is
/// the run of columns of non-skin pixels (sclera, iris, lashes; the actor's SkinModel) in
/// a band through the iris, resampled along the eye line (cv::warpAffine), that contains
/// the iris's column; its midpoint is the centre between the eye corners, which does not
/// move with gaze, while the iris does. nullopt — no shift — when the skin model is not
/// ready, the band leaves the frame, the run reaches the band's end (hair, a glasses rim,
/// a shadow: no corner seen) or is shorter than `min_length_per_es`.
std::optional<double> eye_opening_shift(const cv::Mat& bgr, const SkinModel& skin, cv::Point2d iris_px,
                                        cv::Point2d along_unit, double eye_separation_px,
                                        const EyeOpeningSearch& search = {});

/// The one shift both eyes take from their two eye_opening_shift() readings: gaze is
/// conjugate (both irises turn together), so the mean of the two, and nullopt — no shift —
/// unless both eyes were measured and agree within `max_disagreement_per_es`. A reading of
/// one eye alone, or two that disagree, is a lid, a shadow or a rim rather than gaze (the
/// per-eye shift lost on the validation clip chuck: 0.029 → 0.040 ES).
std::optional<double> conjugate_gaze_shift(std::optional<double> left_shift, std::optional<double> right_shift,
                                           double max_disagreement_per_es);

/// Cold start: a face and two eyes from the cascades Debian ships in opencv-data.
struct CascadeFace {
  cv::Rect face_px;
  cv::Point2d left_eye_px, right_eye_px;
};

class CascadeEyeDetector {
 public:
  /// Loads haarcascade_frontalface_default.xml, haarcascade_lefteye_2splits.xml and
  /// haarcascade_righteye_2splits.xml from `cascade_dir`. Throws faceover::Error.
  explicit CascadeEyeDetector(const std::string& cascade_dir = "/usr/share/opencv4/haarcascades");
  /// The largest face whose upper half yields one eye on each side, or nullopt. Eye
  /// centres are the cascade boxes' centres refined by refine_eye_centre() or, with
  /// `gradient_centres`, by locate_eye_centre() over a window reaching 0.35 ES below the
  /// box centre (the 2splits boxes sometimes sit on the brow).
  /// `search_px` limits the face search (empty = whole frame).
  ///
  /// With `face_box_eyes` (beyond the paper, issue 12), when no face yields both eyes
  /// from the eye cascades — squeezed or laughing eyes, glasses, a landmark mesh drawn
  /// over them — the largest face's eyes are placed by the face box's proportions
  /// (face_box_eye_guess()) and moved onto the iris by the locator `gradient_centres`
  /// chooses (eyes_from_face_box()), as Timm & Barth place their eye regions.
  std::optional<CascadeFace> detect(const cv::Mat& bgr, cv::Rect search_px = {}, bool gradient_centres = false,
                                    bool face_box_eyes = false);
  /// Every face the face cascade finds, largest first, each with its eyes as detect()
  /// places them: from the eye cascades or, where they fail and `face_box_eyes`, from the
  /// face box. A face with neither is left out. Beyond the paper (issue 12 session 14):
  /// what a re-find after a loss chooses among when more than one person is in shot
  /// (RecoveryFace::Actor).
  std::vector<CascadeFace> detect_all(const cv::Mat& bgr, cv::Rect search_px = {}, bool gradient_centres = false,
                                      bool face_box_eyes = false);
  /// The face cascade's boxes in source pixels, largest first (`search_px` empty = the
  /// whole frame): the first half of detect_all(), the cheap one.
  std::vector<cv::Rect> faces(const cv::Mat& bgr, cv::Rect search_px = {});
  /// The face cascade's boxes of widths `min_width_px` … `max_width_px` (source pixels,
  /// 0 < min ≤ max), largest first, over the whole frame. The frame is searched at the
  /// scale that makes `min_width_px` the cascade's 24 px window (never above faces()'
  /// scale), so a face of known size costs a small fraction of faces(): what a check while
  /// tracking can afford (TrackerConfig::recheck_every_frames).
  std::vector<cv::Rect> faces_sized(const cv::Mat& bgr, double min_width_px, double max_width_px);
  /// detect_all()'s second half: the eyes of each of `faces_px` (as faces() returns them).
  std::vector<CascadeFace> eyes_of(const cv::Mat& bgr, const std::vector<cv::Rect>& faces_px, bool gradient_centres,
                                   bool face_box_eyes);

 private:
  /// One eye on each side of `face_px`'s upper half from the eye cascades, or nullopt.
  std::optional<CascadeFace> eyes_in(const cv::Mat& bgr, cv::Rect face_px, bool gradient_centres);

  cv::CascadeClassifier face_, left_eye_, right_eye_;
};

/// Where the eyes of a frontal face sit in a haarcascade_frontalface_default box of
/// width w at (x, y): the subject's right eye at (x + 0.31·w, y + 0.40·w), the left at
/// (x + 0.69·w, y + 0.40·w). Read on the tune clips against the dlib reference (cap12:
/// 0.305 / 0.688 / 0.415; facefilter's video: 0.325 / 0.668 / 0.405, medians).
CascadeFace face_box_eye_guess(cv::Rect face_px);

/// The eyes of the face in `face_px`: face_box_eye_guess() moved onto the irises by the
/// same locator the cascade eyes use — with `gradient_centres` locate_eye_centre() within
/// ±0.15 ES across and ±0.2 ES up and down (wider vertically than around a cascade eye
/// box, because the box's proportions vary with the face: σ of the eye height ≈ 0.04 face
/// widths = 0.1 ES on cap12), without it the paper-era refine_eye_centre() within ±0.2 ES.
/// What CascadeEyeDetector::detect returns with `face_box_eyes` when the eye cascades fail.
CascadeFace eyes_from_face_box(const cv::Mat& bgr, cv::Rect face_px, bool gradient_centres);

}  // namespace faceover::tracker
