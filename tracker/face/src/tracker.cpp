#include "faceover/tracker/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "faceover/support/error.h"

namespace faceover::tracker {
namespace {

using Clock = std::chrono::steady_clock;
double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

constexpr int kFacs[kActionUnitCount] = {2, 4, 6, 9, 12, 16, 20, 26};
// Wrinkle detector index (profile.h order: AU2, AU4, AU9, AU12, AU6) → Observation::aus index.
constexpr std::size_t kDetectorAu[kWrinkleDetectorCount] = {0, 1, 3, 4, 2};
constexpr std::size_t kAu12 = au_index(ActionUnit::Au12);

cv::Rect clip(cv::Rect r, cv::Size s) { return r & cv::Rect(0, 0, s.width, s.height); }

cv::Rect around(cv::Point2d a, cv::Point2d b, double half_w, double half_h) {
  const double x0 = std::min(a.x, b.x) - half_w, x1 = std::max(a.x, b.x) + half_w;
  const double y0 = std::min(a.y, b.y) - half_h, y1 = std::max(a.y, b.y) + half_h;
  return cv::Rect(int(std::floor(x0)), int(std::floor(y0)), int(std::ceil(x1 - x0)) + 1, int(std::ceil(y1 - y0)) + 1);
}

}  // namespace

EyeTemplates cut_actor_templates(const cv::Mat& bgr, cv::Point2d left_iris_px, cv::Point2d right_iris_px,
                                 const TrackerConfig& config) {
  return cut_eye_templates(bgr, left_iris_px, right_iris_px, config.canonical_es_px, config.template_width_per_es,
                           config.template_height_per_es, config.eye_roll_follow);
}

double fused_yaw_rad(double paper_yaw_rad, double points_yaw_rad, const TrackerConfig& c) {
  const double w = std::clamp(c.fused_paper_weight, 0.0, 1.0);
  const double paper = c.fused_paper_yaw_gain > 0 ? paper_yaw_rad / c.fused_paper_yaw_gain : 0.0;
  const double points = c.fused_points_yaw_gain > 0 ? points_yaw_rad / c.fused_points_yaw_gain : 0.0;
  return std::clamp(w * paper + (1 - w) * points, -M_PI / 2, M_PI / 2);
}

void set_option(TrackerConfig& c, const std::string& key, const std::string& value) {
  auto bad = [&]() { throw faceover::Error("tracker option '" + key + "': unknown value '" + value + "'"); };
  // The whole value must be one finite number ("0.04x" and "nan" are errors).
  auto number = [&]() {
    double v = 0;
    std::size_t used = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      bad();
    }
    if (used != value.size() || !std::isfinite(v)) bad();
    return v;
  };
  // Every on/off key takes exactly 0 or 1.
  auto flag = [&]() {
    if (value != "0" && value != "1") bad();
    return value == "1";
  };
  if (key == "eye_centres") {
    if (value == "darkest") c.eye_centres = EyeCentres::Darkest;
    else if (value == "gradient") c.eye_centres = EyeCentres::Gradient;
    else bad();
  } else if (key == "recovery_eye_centres") {
    if (value == "darkest") c.recovery_eye_centres = EyeCentres::Darkest;
    else if (value == "gradient") c.recovery_eye_centres = EyeCentres::Gradient;
    else bad();
  } else if (key == "eye_subpixel") {
    c.eye_refine.subpixel = flag();
  } else if (key == "face_box_eyes") {
    c.face_box_eyes = flag();
  } else if (key == "eye_refine") {
    c.refine_eyes_every_frame = flag();
  } else if (key == "pose") {
    if (value == "paper") c.pose = PoseMethod::Paper;
    else if (value == "points") c.pose = PoseMethod::Points;
    else if (value == "points_pitch") c.pose = PoseMethod::PointsPitch;
    else if (value == "fused") c.pose = PoseMethod::Fused;
    else if (value == "cylinder") c.pose = PoseMethod::Cylinder;
    else bad();
  } else if (key == "recovery") {
    if (value == "widen") c.recovery = Recovery::WidenWindow;
    else if (value == "cascade") c.recovery = Recovery::Cascade;
    else bad();
  } else if (key == "mouth_open") {
    if (value == "fixed") c.mouth_open = MouthOpen::Fixed;
    else if (value == "calibrated") c.mouth_open = MouthOpen::Calibrated;
    else bad();
  } else if (key == "mouth_neutral") {
    if (value == "first") c.mouth_neutral = MouthNeutral::First;
    else if (value == "lowest") c.mouth_neutral = MouthNeutral::Lowest;
    else bad();
  } else if (key == "nose_depth") {
    const double d = number();
    if (!(d > 0)) bad();  // a rejected value leaves the config as it was
    c.nose_depth_per_es = d;
  } else if (key == "eye_offset") {
    c.eye_opening_offset_per_es = number();
  } else if (key == "eye_opening") {
    c.eye_opening_along = flag();
  } else if (key == "eye_report") {
    if (value == "iris") c.eye_report = EyeReport::Iris;
    else if (value == "match") c.eye_report = EyeReport::Match;
    else if (value == "mean") c.eye_report = EyeReport::Mean;
    else bad();
  } else if (key == "eye_refine_reach") {
    const double r = number();
    if (!(r > 0 && r <= 0.5)) bad();
    // Across the eye line ±r, up and down ±0.75 r: the default's 0.08 × 0.06 shape.
    c.eye_refine.half_width_per_es = r;
    c.eye_refine.up_per_es = c.eye_refine.down_per_es = 0.75 * r;
  } else if (key == "eye_refine_down") {
    const double d = number();
    if (!(d >= 0 && d <= 0.5)) bad();
    c.eye_refine.down_per_es = d;
  } else if (key == "eye_roll_follow") {
    c.eye_roll_follow = flag();
  } else if (key == "brow_check") {
    c.brow_check = flag();
  } else if (key == "recheck") {
    const double n = number();
    if (!(n >= 0 && n == std::floor(n) && n <= 100000)) bad();
    c.recheck_every_frames = int(n);
  } else if (key == "recheck_iris_band") {
    const double b = number();
    if (!(b >= 0 && b < 0.3)) bad();
    c.recheck_iris_band_per_es = b;
  } else if (key == "neutral_scale") {
    const double k = number();
    if (!(k == 0 || k >= 1)) bad();
    c.neutral_scale_limit = k;
  } else if (key == "recovery_face") {
    if (value == "largest") c.recovery_face = RecoveryFace::Largest;
    else if (value == "actor") c.recovery_face = RecoveryFace::Actor;
    else bad();
  } else if (key == "mouth_margin") {
    c.mouth_calibration.open_margin = number();
  } else if (key == "au12") {
    if (value == "corners") c.au12_source = Au12Source::LipCorners;
    else if (value == "crows") c.au12_source = Au12Source::CrowsFeet;
    else bad();
  } else if (key == "lip_corner_pull") {
    const double pull = number();
    if (!(pull > 0 && pull < 1)) bad();  // a refused value leaves the configuration as it was
    c.lip_corner_pull_es = pull;
  } else if (key == "brows") {
    if (value == "wrinkles") c.brow_cue = BrowCue::Wrinkles;
    else if (value == "position") c.brow_cue = BrowCue::Position;
    else bad();
  } else if (key == "wrinkle_illum") {
    c.normalise_illumination = flag();
  } else {
    throw faceover::Error("unknown tracker option '" + key +
                          "' (eye_centres, recovery_eye_centres, eye_refine, eye_subpixel, face_box_eyes, pose, recovery, mouth_open, mouth_neutral, mouth_margin, nose_depth, eye_offset, eye_opening, eye_report, eye_refine_reach, eye_refine_down, eye_roll_follow, au12, lip_corner_pull, brows, wrinkle_illum)");
  }
}

int facs_number(std::size_t index) { return index < kActionUnitCount ? kFacs[index] : 0; }

FaceTracker::FaceTracker(TrackerConfig config, std::optional<ActorProfile> profile)
    : config_(std::move(config)), brows_(config_.brow_rule), point_pose_(config_.nose_depth_per_es) {
  cascades_.emplace(config_.cascade_dir);
  if (profile) {
    if (!profile->templates.valid()) throw faceover::Error("tracker: the actor profile has no valid eye templates");
    templates_ = profile->templates;
    skin_ = profile->skin;
    neutral_ = profile->neutral;
    if (profile->has_detectors) profile_detectors_ = profile->detectors;
    if (!profile->nose_template.empty() && profile->point_neutral.valid()) {
      nose_template_ = profile->nose_template;
      point_pose_.set_neutral(profile->point_neutral);
      nose_offset_es_ = {0, config_.nose_offset_per_es};
    }
    if (profile->mouth.valid()) {
      mouth_cal_ = profile->mouth;
      au26_ = Hysteresis(mouth_cal_.open_height, mouth_cal_.close_height);
    }
    // The actor's AU16/AU20 thresholds replace the configured ones (a version-2 profile
    // has none).
    if (profile->mouth_aus && profile->mouth_aus->valid()) {
      config_.mouth.stretch_width = profile->mouth_aus->stretch_width;
      config_.mouth.pucker_max_width = profile->mouth_aus->pucker_max_width;
      config_.mouth.pucker_min_height = profile->mouth_aus->pucker_min_height;
      config_.mouth.pucker_min_aspect = profile->mouth_aus->pucker_min_aspect;
    }
    if (profile->lip_corners && profile->lip_corners->valid()) {
      lip_cal_ = *profile->lip_corners;
      au12_corners_ = WrinkleDetector(lip_cal_.threshold, lip_cal_.c, config_.wrinkle_beta, config_.wrinkle_interval_frames);
    }
  }
}

ActorProfile FaceTracker::profile() const {
  ActorProfile p;
  p.templates = templates_;
  p.neutral = neutral_;
  p.skin = skin_;
  p.has_detectors = wrinkles_[0].initialised();
  if (point_pose_.valid()) {
    p.nose_template = nose_template_;
    p.point_neutral = point_pose_.neutral();
  }
  p.mouth = mouth_cal_;
  p.mouth_aus = MouthAuThresholds{config_.mouth.stretch_width, config_.mouth.pucker_max_width,
                                  config_.mouth.pucker_min_height, config_.mouth.pucker_min_aspect};
  for (std::size_t i = 0; i < kWrinkleDetectorCount; ++i) p.detectors[i] = {wrinkles_[i].threshold(), wrinkles_[i].c()};
  if (au12_corners_.initialised())
    p.lip_corners = LipCornerCalibration{lip_cal_.neutral_width, au12_corners_.threshold(), au12_corners_.c()};
  return p;
}

std::optional<CascadeFace> FaceTracker::find_face(const cv::Mat& bgr, EyeCentres locator, Observation& obs) {
  obs.cold_started = true;
  obs.cascade_face = cascades_->detect(bgr, {}, locator == EyeCentres::Gradient, config_.face_box_eyes);
  return obs.cascade_face;
}

std::vector<CascadeFace> FaceTracker::find_faces(const cv::Mat& bgr, EyeCentres locator, Observation& obs) {
  obs.cold_started = true;
  std::vector<CascadeFace> faces = cascades_->detect_all(bgr, {}, locator == EyeCentres::Gradient, config_.face_box_eyes);
  obs.cascade_face = faces.empty() ? std::nullopt : std::optional<CascadeFace>(faces.front());
  return faces;
}

bool FaceTracker::cold_start(const cv::Mat& bgr, Observation& obs) {
  const auto t0 = Clock::now();
  const auto face = find_face(bgr, config_.eye_centres, obs);
  if (face) {
    EyeTemplates t = cut_actor_templates(bgr, face->left_eye_px, face->right_eye_px, config_);
    if (t.valid()) {
      templates_ = t;
      template_centres_ = IrisPair{face->left_eye_px, face->right_eye_px};
      obs.templates_cut = true;
      have_last_ = true;
      last_left_ = face->left_eye_px;
      last_right_ = face->right_eye_px;
    }
  }
  obs.timings.cold_start_us = us_since(t0);
  return templates_.valid();
}

std::optional<EyePair> FaceTracker::search_pair(const cv::Mat& bgr, cv::Rect window, double es_guess,
                                                double max_change, bool lost_search, double angle_rad, double iris_band_per_es) {
  window = clip(window, bgr.size());
  if (window.empty() || !(es_guess > 1)) return std::nullopt;
  const double tes = templates_.eye_separation_px;
  PairScoring scoring = config_.scoring;
  scoring.expected_separation_px = es_guess;
  scoring.max_separation_change = max_change;
  scoring.expected_angle_rad = angle_rad;
  if (neutral_.valid() && config_.neutral_scale_limit > 0) {
    scoring.min_separation_px = neutral_.eye_separation_px / config_.neutral_scale_limit;
    scoring.max_separation_px = neutral_.eye_separation_px * config_.neutral_scale_limit;
  }
  std::vector<double> scales{tes / es_guess};
  if (config_.multi_scale) {
    scales.push_back(scales[0] * 0.95);
    scales.push_back(scales[0] * 1.05);
    if (lost_search) {
      scales.push_back(scales[0] * 0.85);
      scales.push_back(scales[0] * 1.15);
    }
  }
  std::optional<EyePair> best;
  std::vector<EyeCandidate> lefts, rights;
  for (double s : scales) {
    EyeSearch search{window, s, 4, config_.min_quality, config_.subpixel, angle_rad, iris_band_per_es};
    match_eyes(bgr, templates_, search, lefts, rights);
    // One skin mask over the union of the candidate pairs' strips serves every pair's
    // "nose" test.
    cv::Rect area;
    for (const auto& l : lefts)
      for (const auto& r : rights)
        if (l.centre_px.x > r.centre_px.x) area |= skin_strip_between(l.centre_px, r.centre_px);
    area = clip(area, bgr.size());
    const cv::Mat skin_mask = area.empty() ? cv::Mat() : skin_.mask(bgr, area);
    const auto between = [&](cv::Point2d l, cv::Point2d r) { return skin_between_eyes(skin_mask, area.tl(), l, r); };
    const auto pair = best_pair(lefts, rights, between, scoring);
    if (pair && (!best || pair->score > best->score)) best = pair;
  }
  return best;
}

std::optional<EyePair> FaceTracker::pair_under(const cv::Mat& bgr, const EyePair& chosen, double es_guess,
                                               bool lost_search, double angle_rad) {
  // A brow is a dark bar over an eye, and an eye has nothing eye-like just below it: a pair
  // the templates score better in a band below the chosen one, scored against the same
  // last pair (es_guess, angle_rad), is the eyes under a brow pair.
  const cv::Point2d l = chosen.left.centre_px, r = chosen.right.centre_px;
  const double es = cv::norm(l - r);
  const double a = eye_line_angle_rad(l, r);
  const cv::Point2d down(-std::sin(a), std::cos(a));
  const double d = config_.brow_check_down_per_es * es, h = config_.brow_check_half_per_es * es;
  const double k = es_guess / templates_.eye_separation_px;
  const cv::Rect band = around(l + d * down, r + d * down, h + k * templates_.left.cols / 2.0 + 2,
                               h + k * templates_.left.rows / 2.0 + 2);
  const auto lower = search_pair(bgr, band, es_guess, config_.scoring.max_separation_change, lost_search, angle_rad);
  if (lower && lower->score > chosen.score && (lower->left.centre_px - l).dot(down) > 0.5 * d &&
      (lower->right.centre_px - r).dot(down) > 0.5 * d)
    return lower;
  return std::nullopt;
}

std::optional<EyePair> FaceTracker::pair_in_faces(const cv::Mat& bgr, const std::vector<CascadeFace>& faces,
                                                  Observation& obs, double iris_band_per_es) {
  // With more than one person in shot, the face the actor's own templates match best is
  // the actor's, wherever it is and however large (RecoveryFace::Actor).
  const double max_change = std::max(config_.scoring.max_separation_change, 0.5);
  std::optional<EyePair> best;
  for (const auto& face : faces) {
    const double es_guess = cv::norm(face.left_eye_px - face.right_eye_px);
    const cv::Rect window(face.face_px.x, face.face_px.y, face.face_px.width, face.face_px.height * 3 / 5);
    const auto pair = search_pair(bgr, window, es_guess, max_change, true, 0.0, iris_band_per_es);
    if (pair && (!best || pair->score > best->score)) {
      best = pair;
      obs.cascade_face = face;
    }
  }
  return best;
}

std::optional<EyePair> FaceTracker::recheck(const cv::Mat& bgr, const EyePair& followed, Observation& obs) {
  // The recovery's search over every face the cascade sees, each face's scale from its
  // box's proportions (no eye cascades: this runs while tracking). The followed pair stands
  // unless the templates match better there with an eye somewhere else: a pair that slid
  // off the eyes (onto a curtain, or one eye onto its brow) has nothing in the window it
  // follows to bring it back, and no loss to start a recovery.
  const auto tc = Clock::now();
  // Faces the actor's could be: within the neutral scale bound of the neutral head's (or,
  // before there is one, of the followed pair's), a box 2.63 ES wide (face_box_eye_guess's
  // proportions).
  const double es_ref = neutral_.valid() ? neutral_.eye_separation_px
                                         : cv::norm(followed.left.centre_px - followed.right.centre_px);
  const CascadeFace unit = face_box_eye_guess(cv::Rect(0, 0, 1000, 1000));
  const double box_per_es = 1000.0 / cv::norm(unit.left_eye_px - unit.right_eye_px);
  const double range = std::max(config_.neutral_scale_limit, 2.0);
  std::vector<CascadeFace> faces;
  for (const auto& box : cascades_->faces_sized(bgr, box_per_es * es_ref / range, box_per_es * es_ref * range))
    faces.push_back(face_box_eye_guess(box));
  Observation scratch;  // cascade_face only when the pair is taken
  const auto quality = [](const EyePair& p) { return 0.5 * (p.left.quality + p.right.quality); };
  const double es = cv::norm(followed.left.centre_px - followed.right.centre_px);
  // With recheck_iris_band_per_es both sides are scored without the iris band: the followed
  // pair by the best masked match just around it, the faces' pairs by a masked search.
  double followed_quality = quality(followed);
  const double band = config_.recheck_iris_band_per_es;
  if (band > 0) {
    const double k = es / templates_.eye_separation_px;
    const cv::Rect near = around(followed.left.centre_px, followed.right.centre_px,
                                 0.1 * es + k * templates_.left.cols / 2.0 + 2, 0.1 * es + k * templates_.left.rows / 2.0 + 2);
    const auto again = search_pair(bgr, near, es, config_.scoring.max_separation_change, false,
                                   eye_line_angle_rad(followed.left.centre_px, followed.right.centre_px), band);
    followed_quality = again ? quality(*again) : 0.0;
  }
  std::optional<EyePair> other = pair_in_faces(bgr, faces, scratch, band);
  const bool elsewhere =
      other && std::max(cv::norm(other->left.centre_px - followed.left.centre_px),
                        cv::norm(other->right.centre_px - followed.right.centre_px)) > config_.recheck_moved_per_es * es;
  if (elsewhere && other->score >= config_.min_pair_score &&
      quality(*other) > followed_quality + config_.recheck_quality_margin) {
    obs.rechecked = true;
    obs.cascade_face = scratch.cascade_face;
  } else {
    other.reset();
  }
  obs.timings.cold_start_us += us_since(tc);
  return other;
}

bool FaceTracker::locate_eyes(const cv::Mat& bgr, Observation& obs) {
  const auto t0 = Clock::now();
  const double tes = templates_.eye_separation_px;
  const double th_half_w = templates_.left.cols / 2.0, th_half_h = templates_.left.rows / 2.0;
  std::optional<EyePair> best;
  if (have_last_ && !(config_.recovery == Recovery::Cascade && lost_frames_ >= config_.cascade_after_lost)) {
    const double es_guess = cv::norm(last_left_ - last_right_);
    // The window grows with every lost frame (the paper's "recover when lost").
    const double grow = 1.0 + lost_frames_;
    const double k = es_guess / tes;
    const cv::Rect window =
        around(last_left_, last_right_, grow * config_.window_half_width_per_es * es_guess + k * th_half_w + 2,
               grow * config_.window_half_height_per_es * es_guess + k * th_half_h + 2);
    // Followed from the last pair while tracking (eye_roll_follow); the search on the frame
    // the cold start cut the templates on starts level.
    const double angle =
        config_.eye_roll_follow && !obs.cold_started ? eye_line_angle_rad(last_left_, last_right_) : 0.0;
    best = search_pair(bgr, window, es_guess, config_.scoring.max_separation_change, lost_frames_ > 0, angle);
    if (best && config_.brow_check) {
      if (auto eyes = pair_under(bgr, *best, es_guess, lost_frames_ > 0, angle)) best = eyes;
    }
    if (best && config_.recheck_every_frames > 0 && ++frames_since_recheck_ >= config_.recheck_every_frames) {
      frames_since_recheck_ = 0;
      if (auto other = recheck(bgr, *best, obs)) best = other;
    }
  } else if (config_.recovery == Recovery::Cascade || !have_last_) {
    // Find the face again (or, with a profile, the first time) and match the actor's
    // templates over its upper part at the scale the cascade suggests. A search from a
    // cascade face or the whole frame starts level.
    const double max_change = std::max(config_.scoring.max_separation_change, 0.5);
    const auto tc = Clock::now();
    std::vector<CascadeFace> faces;
    if (config_.recovery_face == RecoveryFace::Actor) {
      faces = find_faces(bgr, config_.recovery_eye_centres, obs);
    } else if (auto face = find_face(bgr, config_.recovery_eye_centres, obs)) {
      faces.push_back(*face);
    }
    obs.timings.cold_start_us += us_since(tc);
    best = pair_in_faces(bgr, faces, obs);
    // No face (obs.cascade_face, set by find_face/find_faces, stays the largest when none
    // pairs): the whole frame.
    if (faces.empty() && have_last_) {
      best = search_pair(bgr, cv::Rect(0, 0, bgr.cols, bgr.rows), cv::norm(last_left_ - last_right_),
                         config_.scoring.max_separation_change, true, 0.0);
    } else if (faces.empty() && neutral_.valid()) {
      best = search_pair(bgr, cv::Rect(0, 0, bgr.cols, bgr.rows), neutral_.eye_separation_px, max_change, true, 0.0);
    } else if (faces.empty()) {
      // Templates but nothing else (a profile without a neutral head) and no face from
      // the cascades: the whole frame, at eye separations from 1× to ~4× the templates'.
      const cv::Rect window(0, 0, bgr.cols, bgr.rows);
      PairScoring scoring = config_.scoring;
      scoring.max_separation_change = max_change;
      std::optional<EyePair> first;
      double es_guess = 0;
      std::vector<EyeCandidate> lefts, rights;
      for (double g = tes; g <= 4.5 * tes && g <= bgr.cols; g *= 1.5) {
        scoring.expected_separation_px = g;
        match_eyes(bgr, templates_, {window, tes / g, 4, config_.min_quality, config_.subpixel}, lefts, rights);
        const auto pair = best_pair(lefts, rights, {}, scoring);
        if (pair && (!first || pair->score > first->score)) {
          first = pair;
          es_guess = cv::norm(pair->left.centre_px - pair->right.centre_px);
        }
      }
      best = search_pair(bgr, window, es_guess, max_change, true, 0.0);
    }
  }
  obs.timings.eyes_us = us_since(t0);
  if (!best || best->score < config_.min_pair_score) return false;
  obs.left_eye_px = obs.left_match_px = best->left.centre_px;
  obs.right_eye_px = obs.right_match_px = best->right.centre_px;
  if (config_.refine_eyes_every_frame) {
    // The match keeps whatever point the templates were cut at; pulling each frame onto
    // the iris stops a constant offset and slow drift (issue 12).
    const double es = cv::norm(obs.left_eye_px - obs.right_eye_px);
    obs.left_eye_px = locate_eye_centre(bgr, obs.left_eye_px, es, config_.eye_refine);
    obs.right_eye_px = locate_eye_centre(bgr, obs.right_eye_px, es, config_.eye_refine);
  }
  obs.confidence = float(std::clamp(0.5 * (best->left.quality + best->right.quality), 0.0, 1.0));
  return true;
}

void FaceTracker::measure(const cv::Mat& bgr, Observation& obs) {
  const double es = cv::norm(obs.left_eye_px - obs.right_eye_px);
  obs.eye_separation_px = es;
  obs.bridge_of_nose_px = 0.5 * (obs.left_eye_px + obs.right_eye_px);
  const cv::Point2d bn = obs.bridge_of_nose_px;

  auto t = Clock::now();
  if (!skin_.ready()) {
    // The paper's sample "near the eyes": the cheeks and nose just below them.
    const cv::Rect sample(int(std::lround(obs.right_eye_px.x - 0.1 * es)), int(std::lround(bn.y + 0.3 * es)),
                          int(std::lround(1.2 * es)), int(std::lround(0.25 * es)) + 1);
    skin_ = SkinModel::sample(bgr, sample, config_.skin_luma_weight);
  }
  obs.timings.skin_us = us_since(t);

  t = Clock::now();
  obs.head_sides = find_head_sides(bgr, skin_, bn, es, config_.head_scan);
  obs.timings.head_us = us_since(t);

  t = Clock::now();
  PoseFeatures f{obs.left_eye_px, obs.right_eye_px, obs.head_sides.left_x_px, obs.head_sides.right_x_px, bn};
  if (!neutral_.valid() && obs.head_sides.width_px() > 0.5 * es) neutral_ = make_neutral(f);
  if (neutral_.valid()) {
    HeadPose pose = estimate_pose(f, neutral_);
    if (config_.pose == PoseMethod::Cylinder) pose.yaw_rad = cylinder_yaw_rad(pose.delta, neutral_);
    obs.yaw_rad = pose.yaw_rad;
    obs.pitch_rad = pose.pitch_rad;
    obs.roll_rad = pose.roll_rad;
    obs.faps = to_faps(pose);
  } else {
    obs.roll_rad = roll_rad(f);
    obs.faps = to_faps({0, 0, obs.roll_rad, 0, 1});
  }
  if (config_.pose != PoseMethod::Paper && neutral_.valid()) point_pose(bgr, obs);
  obs.regions = make_regions(obs.left_eye_px, obs.right_eye_px, obs.head_sides, bgr.size());
  obs.timings.pose_us = us_since(t);

  t = Clock::now();
  const MouthMeasurement m = measure_mouth(bgr, obs.regions.mouth, es, config_.mouth);
  obs.mouth_width = m.width;
  obs.mouth_height = m.height;
  obs.mouth_open = m.open;
  obs.mouth_bounds_px = m.bounds_px;
  obs.mouth_outline = m.outline_mask;
  const double aspect = m.width > 0 ? m.height / m.width : 0.0;
  // Mouth AUs are levels (paper §3.1): the chain takes their intensity.
  obs.aus[5] = {aspect, config_.mouth.pucker_min_aspect, int(m.au16), m.au16_intensity, m.au16_intensity};
  obs.aus[6] = {m.width, config_.mouth.stretch_width, int(m.au20), m.au20_intensity, m.au20_intensity};
  if (config_.mouth_open == MouthOpen::Calibrated) {
    // The neutral frame's mouth is taken as closed; a later one more closed than it shows
    // that it was open (MouthNeutral::Lowest), and only the tracker's own calibration moves.
    if (!mouth_cal_.valid() ||
        (mouth_cal_own_ && config_.mouth_neutral == MouthNeutral::Lowest && m.height < mouth_cal_.neutral_height)) {
      const auto t = calibrate_mouth(m.height, config_.mouth_calibration);
      mouth_cal_ = {m.height, t.open_height, t.close_height};
      mouth_cal_own_ = true;
      au26_.set_thresholds(t.open_height, t.close_height);  // still off on the neutral frame
    }
    const bool open = au26_.push(m.height);
    // The level the chain takes stays the measured height's ramp; only the 0/1 state is calibrated.
    obs.aus[7] = {m.height, au26_.on() ? mouth_cal_.close_height : mouth_cal_.open_height, open ? 1 : 0,
                  m.au26_intensity, m.au26_intensity};
  } else {
    obs.aus[7] = {m.height, config_.mouth.jaw_drop_height, int(m.au26), m.au26_intensity, m.au26_intensity};
  }
  if (config_.au12_source == Au12Source::LipCorners)
    obs.lip_corners = find_lip_corners(bgr, obs.right_eye_px, obs.left_eye_px, config_.lip_corners);
  obs.timings.mouth_us = us_since(t);

  t = Clock::now();
  const double k = config_.canonical_es_px / es;
  const bool norm = config_.normalise_illumination;
  const double crows = 0.5 * (wrinkle_score(bgr, obs.regions.left_crows_feet, k, norm) +
                              wrinkle_score(bgr, obs.regions.right_crows_feet, k, norm));
  const std::array<double, kWrinkleDetectorCount> scores{wrinkle_score(bgr, obs.regions.forehead, k, norm),
                                                         wrinkle_score(bgr, obs.regions.brow, k, norm),
                                                         wrinkle_score(bgr, obs.regions.nose, k, norm), crows, crows};
  for (std::size_t i = 0; i < kWrinkleDetectorCount; ++i) {
    auto& d = wrinkles_[i];
    if (!d.initialised()) {
      if (profile_detectors_)
        d = WrinkleDetector((*profile_detectors_)[i].threshold, (*profile_detectors_)[i].c, config_.wrinkle_beta,
                            config_.wrinkle_interval_frames);
      else {
        // The first tracked frame is the neutral one: its score is the residual wrinkling.
        const double c = config_.wrinkle_c_per_neutral * scores[i];
        d = WrinkleDetector(scores[i] + c, c, config_.wrinkle_beta, config_.wrinkle_interval_frames);
      }
    }
    const double threshold = d.threshold();
    const bool active = d.push(scores[i]);
    const float intensity = threshold > 0 ? float(std::clamp((scores[i] - threshold) / threshold, 0.0, 1.0)) : 0.f;
    // Wrinkle detectors are bivalent (paper §3.1): the chain takes their state.
    obs.aus[kDetectorAu[i]] = {scores[i], threshold, active ? 1 : 0, intensity, active ? 1.f : 0.f};
  }
  if (config_.au12_source == Au12Source::LipCorners) read_au12_from_corners(obs);
  if (config_.brow_cue == BrowCue::Position) {
    const cv::Point2d along = (obs.left_eye_px - obs.right_eye_px) * (1.0 / es);
    obs.brows = brows_.push(brow_height_per_es(bgr, obs.left_eye_px, along, es, config_.brow_search),
                            brow_height_per_es(bgr, obs.right_eye_px, along, es, config_.brow_search));
    const BrowRule& r = config_.brow_rule;
    const double raise = obs.brows.raise_per_es;
    const double t2 = obs.brows.au2 ? r.raise_off_per_es : r.raise_on_per_es;
    const double t4 = obs.brows.au4 ? r.lower_off_per_es : r.lower_on_per_es;
    // A level for the chain's intensity like the mouth AUs': the measure over twice its threshold.
    const auto level = [](double x, double t) { return float(std::clamp(x / (2 * t), 0.0, 1.0)); };
    obs.aus[au_index(ActionUnit::Au2)] = {raise, t2, obs.brows.au2 ? 1 : 0, level(raise, r.raise_on_per_es), obs.brows.au2 ? 1.f : 0.f};
    obs.aus[au_index(ActionUnit::Au4)] = {-raise, t4, obs.brows.au4 ? 1 : 0, level(-raise, r.lower_on_per_es), obs.brows.au4 ? 1.f : 0.f};
  }
  obs.timings.wrinkles_us = us_since(t);
}

void FaceTracker::read_au12_from_corners(Observation& obs) {
  const LipCorners& lc = obs.lip_corners;
  if (!au12_corners_.initialised()) {
    if (!lc.found) {
      obs.aus[kAu12] = {};
      return;
    }
    // The first frame whose corners are read is the neutral one, as for the wrinkles.
    const double c = config_.lip_corner_pull_es;
    lip_cal_ = {lc.width, lc.width + c, c};
    au12_corners_ = WrinkleDetector(lip_cal_.threshold, c, config_.wrinkle_beta, config_.wrinkle_interval_frames);
  }
  const double threshold = au12_corners_.threshold();
  // A frame without a reading (a hand over the mouth, a shadow across it) keeps the last
  // state rather than dropping the smile for a frame, and does not feed the detector's mean.
  if (lc.found) au12_on_ = au12_corners_.push(lc.width);
  const double score = lc.found ? lc.width : 0.0;
  const float intensity =
      lc.found ? float(std::clamp((lc.width - threshold) / au12_corners_.c(), 0.0, 1.0)) : (au12_on_ ? 1.f : 0.f);
  obs.aus[kAu12] = {score, threshold, au12_on_ ? 1 : 0, intensity, au12_on_ ? 1.f : 0.f};
}

void FaceTracker::point_pose(const cv::Mat& bgr, Observation& obs) {
  const double es = obs.eye_separation_px;
  const cv::Point2d along = (obs.left_eye_px - obs.right_eye_px) * (1.0 / es);  // image right at roll 0
  const cv::Point2d across(-along.y, along.x);                                  // image down at roll 0
  const double k = config_.canonical_es_px / es;
  const cv::Size tsize(std::max(5, int(std::lround(config_.nose_width_per_es * config_.canonical_es_px)) | 1),
                       std::max(5, int(std::lround(config_.nose_height_per_es * config_.canonical_es_px)) | 1));
  if (!point_pose_.valid()) {
    // This is the neutral frame (or the first one the nose fits in): its points are the model.
    const cv::Point2d nose = obs.bridge_of_nose_px + across * (config_.nose_offset_per_es * es);
    cv::Mat t = cut_patch(bgr, nose, k, tsize);
    if (t.empty() || !point_pose_.set_neutral({obs.right_eye_px, obs.left_eye_px, nose, bgr.size()})) return;
    nose_template_ = t;
    nose_offset_es_ = {0, config_.nose_offset_per_es};
  }
  const cv::Point2d predicted =
      obs.bridge_of_nose_px + (along * nose_offset_es_.x + across * nose_offset_es_.y) * es;
  const double hw = 0.2 * es + tsize.width / (2 * k) + 2, hh = 0.15 * es + tsize.height / (2 * k) + 2;
  const cv::Rect window(int(std::floor(predicted.x - hw)), int(std::floor(predicted.y - hh)), int(std::ceil(2 * hw)) + 1,
                        int(std::ceil(2 * hh)) + 1);
  const auto m = match_patch(bgr, nose_template_, window, k);
  std::optional<HeadPose> pose;
  if (m && m->quality >= config_.nose_min_quality) {
    obs.nose_px = m->centre_px;
    obs.nose_found = true;
    const cv::Point2d d = (m->centre_px - obs.bridge_of_nose_px) * (1.0 / es);
    nose_offset_es_ = {d.dot(along), d.dot(across)};
    pose = point_pose_.estimate(obs.right_eye_px, obs.left_eye_px, m->centre_px);
  }
  if (pose) last_point_pose_ = pose;
  if (!last_point_pose_) return;  // keep the paper's angles until the nose has been seen
  // Roll stays the eye line (the paper's, the same for every method).
  if (config_.pose == PoseMethod::Points) obs.yaw_rad = last_point_pose_->yaw_rad;
  if (config_.pose == PoseMethod::Fused) obs.yaw_rad = fused_yaw_rad(obs.yaw_rad, last_point_pose_->yaw_rad, config_);
  obs.pitch_rad = last_point_pose_->pitch_rad;
  obs.faps = to_faps({obs.yaw_rad, obs.pitch_rad, obs.roll_rad, 0, 1});
}

Observation FaceTracker::track(const cv::Mat& bgr, uint64_t timestamp_ns) {
  const auto t0 = Clock::now();
  Observation obs;
  obs.timestamp_ns = timestamp_ns;
  if (bgr.empty() || bgr.type() != CV_8UC3 || bgr.cols < 16 || bgr.rows < 16) {
    obs.status = TrackStatus::BadFrame;
    obs.timings.total_us = us_since(t0);
    return obs;
  }
  try {
    if (!templates_.valid() && !cold_start(bgr, obs)) {
      obs.status = TrackStatus::Searching;
    } else if (locate_eyes(bgr, obs)) {
      obs.found = true;
      obs.status = TrackStatus::Tracked;
      have_last_ = true;
      last_left_ = obs.left_eye_px;
      last_right_ = obs.right_eye_px;
      lost_frames_ = 0;
      measure(bgr, obs);
      obs.left_iris_px = obs.left_eye_px;
      obs.right_iris_px = obs.right_eye_px;
      // Only the reported centres move: every stage above (skin sample, head-side row,
      // regions, pose) keeps working from the iris it was built and measured on — moving
      // them too changed the head-side scan and lost yaw on the validation clips.
      if (config_.eye_report == EyeReport::Match) {
        obs.left_eye_px = obs.left_match_px;
        obs.right_eye_px = obs.right_match_px;
      } else if (config_.eye_report == EyeReport::Mean) {
        obs.left_eye_px = 0.5 * (obs.left_match_px + obs.left_iris_px);
        obs.right_eye_px = 0.5 * (obs.right_match_px + obs.right_iris_px);
      }
      if (config_.eye_opening_along) {
        const cv::Point2d d = obs.left_eye_px - obs.right_eye_px;
        const double es = cv::norm(d);
        const cv::Point2d along = d * (1.0 / es);
        const auto sl = eye_opening_shift(bgr, skin_, obs.left_iris_px, along, es, config_.eye_opening);
        const auto sr = eye_opening_shift(bgr, skin_, obs.right_iris_px, along, es, config_.eye_opening);
        if (const auto g = conjugate_gaze_shift(sl, sr, config_.eye_opening.max_disagreement_per_es)) {
          obs.left_eye_px += along * (*g * es);
          obs.right_eye_px += along * (*g * es);
        }
      }
      if (config_.eye_opening_offset_per_es != 0) {
        const cv::Point2d d = obs.left_iris_px - obs.right_iris_px;
        const cv::Point2d down(-d.y, d.x);  // perpendicular to the eye line, image down at roll 0
        obs.left_eye_px += down * config_.eye_opening_offset_per_es;
        obs.right_eye_px += down * config_.eye_opening_offset_per_es;
      }
    } else {
      obs.status = TrackStatus::Lost;
      obs.confidence = 0;
      ++lost_frames_;
    }
  } catch (const cv::Exception&) {
    // OpenCV rejects some degenerate geometry (e.g. a window thinner than a template);
    // that is a lost frame, not a failure of the caller.
    obs = Observation{};
    obs.timestamp_ns = timestamp_ns;
    obs.status = TrackStatus::Lost;
    ++lost_frames_;
  }
  obs.timings.total_us = us_since(t0);
  return obs;
}

}  // namespace faceover::tracker
