#include "faceover/tracker/eyes.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "faceover/support/error.h"

namespace faceover::tracker {
namespace {

cv::Rect clip(cv::Rect r, cv::Size s) { return r & cv::Rect(0, 0, s.width, s.height); }

cv::Mat grey_of(const cv::Mat& bgr_roi) {
  cv::Mat g;
  cv::cvtColor(bgr_roi, g, cv::COLOR_BGR2GRAY);
  return g;
}

}  // namespace

double parabolic_offset(float a, float b, float c) {
  const double den = double(a) - 2.0 * b + c;
  if (std::abs(den) < 1e-12) return 0.0;
  return std::clamp(0.5 * (double(a) - c) / den, -0.5, 0.5);
}

cv::Point2d EyeLineBand::to_frame(cv::Point2d uv) const {
  return anchor_px + (along * (uv.x - anchor_band.x) + across() * (uv.y - anchor_band.y)) * (1.0 / scale);
}

bool EyeLineBand::inside(cv::Size frame) const {
  for (double u : {0.0, double(size.width - 1)})
    for (double v : {0.0, double(size.height - 1)}) {
      const cv::Point2d p = to_frame({u, v});
      if (p.x < 0 || p.y < 0 || p.x > frame.width - 1 || p.y > frame.height - 1) return false;
    }
  return true;
}

cv::Rect EyeLineBand::source_rect(cv::Size frame) const {
  std::vector<cv::Point2f> box;
  for (double u : {0.0, double(size.width)})
    for (double v : {0.0, double(size.height)}) box.emplace_back(to_frame({u, v}));
  return (cv::boundingRect(box) + cv::Size(2, 2) - cv::Point(1, 1)) & cv::Rect(0, 0, frame.width, frame.height);
}

cv::Mat EyeLineBand::resample(const cv::Mat& src, cv::Point o) const {
  const cv::Point2d c = across();
  // dst (u, v) -> src = anchor + along·(u − anchor_band.x)/scale + across·(v − anchor_band.y)/scale − o.
  const cv::Mat m = (cv::Mat_<double>(2, 3) << along.x / scale, c.x / scale,
                     anchor_px.x - (along.x * anchor_band.x + c.x * anchor_band.y) / scale - o.x, along.y / scale,
                     c.y / scale, anchor_px.y - (along.y * anchor_band.x + c.y * anchor_band.y) / scale - o.y);
  cv::Mat band;
  cv::warpAffine(src, band, m, size, cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return band;
}

namespace {

/// The grey image `size` (working pixels) whose centre is `c` in `bgr`, at scale k and
/// turned by `angle` (working = k·R(−angle)·(source − c) + the image's centre): the one map
/// behind cut_patch and the turned eye search. `inside` (when given) says whether the
/// source pixels it reads all lie in the frame; those outside take `border`.
cv::Mat turned_grey(const cv::Mat& bgr, cv::Point2d c, double k, cv::Size size, double angle, int border, bool* inside) {
  const double ca = std::cos(angle), sa = std::sin(angle);
  // Source rectangle a little larger than the image (turned, its bounding box).
  const double half_w = ((std::abs(ca) * size.width + std::abs(sa) * size.height) / 2.0 + 2) / k;
  const double half_h = ((std::abs(sa) * size.width + std::abs(ca) * size.height) / 2.0 + 2) / k;
  const cv::Rect want(int(std::floor(c.x - half_w)), int(std::floor(c.y - half_h)), int(std::ceil(2 * half_w)) + 1,
                      int(std::ceil(2 * half_h)) + 1);
  const cv::Rect src = clip(want, bgr.size());
  if (inside) *inside = src == want;
  if (src.empty()) return {};
  // Relative to the crop's corner.
  const double x = c.x - src.x, y = c.y - src.y;
  const cv::Mat m = (cv::Mat_<double>(2, 3) << k * ca, k * sa, (size.width - 1) / 2.0 - k * (ca * x + sa * y), -k * sa,
                     k * ca, (size.height - 1) / 2.0 - k * (-sa * x + ca * y));
  cv::Mat out;
  cv::warpAffine(grey_of(bgr(src)), out, m, size, k < 1 ? cv::INTER_AREA : cv::INTER_LINEAR, border);
  return out;
}

}  // namespace

double eye_line_angle_rad(cv::Point2d left_eye_px, cv::Point2d right_eye_px) {
  return std::atan2(left_eye_px.y - right_eye_px.y, left_eye_px.x - right_eye_px.x);
}

cv::Mat cut_patch(const cv::Mat& bgr, cv::Point2d c, double k, cv::Size size, double angle) {
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(k > 0) || size.width <= 0 || size.height <= 0) return {};
  bool inside = false;
  cv::Mat out = turned_grey(bgr, c, k, size, angle, cv::BORDER_CONSTANT, &inside);
  return inside ? out : cv::Mat();
}

std::optional<EyeCandidate> match_patch(const cv::Mat& bgr, const cv::Mat& templ, cv::Rect window, double scale) {
  if (bgr.empty() || bgr.type() != CV_8UC3 || templ.empty() || !(scale > 0)) return std::nullopt;
  const cv::Rect win = clip(window, bgr.size());
  if (win.empty()) return std::nullopt;
  cv::Mat g = grey_of(bgr(win)), work;
  cv::resize(g, work, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (work.cols < templ.cols || work.rows < templ.rows) return std::nullopt;
  cv::Mat resp;
  cv::matchTemplate(work, templ, resp, cv::TM_CCOEFF_NORMED);
  double q = 0;
  cv::Point p;
  cv::minMaxLoc(resp, nullptr, &q, nullptr, &p);
  const double wx = p.x + (templ.cols - 1) / 2.0, wy = p.y + (templ.rows - 1) / 2.0;
  return EyeCandidate{{win.x + (wx + 0.5) / scale - 0.5, win.y + (wy + 0.5) / scale - 0.5}, q};
}

EyeTemplates cut_eye_templates(const cv::Mat& bgr, cv::Point2d left_eye_px, cv::Point2d right_eye_px,
                               double canonical_es_px, double width_per_es, double height_per_es, bool level) {
  EyeTemplates t;
  if (bgr.empty() || bgr.type() != CV_8UC3) return t;
  const double es = cv::norm(left_eye_px - right_eye_px);
  if (!(es > 1.0) || !(canonical_es_px > 1.0)) return t;
  const double k = canonical_es_px / es;
  const int tw = std::max(5, int(std::lround(width_per_es * canonical_es_px)) | 1);
  const int th = std::max(5, int(std::lround(height_per_es * canonical_es_px)) | 1);
  const double angle = level ? eye_line_angle_rad(left_eye_px, right_eye_px) : 0.0;
  t.left = cut_patch(bgr, left_eye_px, k, {tw, th}, angle);
  t.right = cut_patch(bgr, right_eye_px, k, {tw, th}, angle);
  if (t.left.empty() || t.right.empty()) return {};
  t.eye_separation_px = canonical_es_px;
  return t;
}

std::vector<EyeCandidate> response_peaks(const cv::Mat& response, int max_count, double min_quality,
                                         int min_separation, bool subpixel) {
  std::vector<EyeCandidate> out;
  if (response.empty() || response.type() != CV_32FC1 || max_count <= 0) return out;
  cv::Mat r = response.clone();
  for (int i = 0; i < max_count; ++i) {
    double maxv = 0;
    cv::Point p;
    cv::minMaxLoc(r, nullptr, &maxv, nullptr, &p);
    if (!(maxv >= min_quality)) break;
    cv::Point2d c(p.x, p.y);
    if (subpixel) {
      if (p.x > 0 && p.x < response.cols - 1)
        c.x += parabolic_offset(response.at<float>(p.y, p.x - 1), response.at<float>(p.y, p.x),
                                response.at<float>(p.y, p.x + 1));
      if (p.y > 0 && p.y < response.rows - 1)
        c.y += parabolic_offset(response.at<float>(p.y - 1, p.x), response.at<float>(p.y, p.x),
                                response.at<float>(p.y + 1, p.x));
    }
    out.push_back({c, maxv});
    cv::rectangle(r, cv::Rect(p.x - min_separation, p.y - min_separation, 2 * min_separation + 1, 2 * min_separation + 1),
                  cv::Scalar(-2.0), cv::FILLED);
  }
  return out;
}

std::optional<double> score_pair(const EyeCandidate& left, const EyeCandidate& right, double skin_between,
                                 const PairScoring& s) {
  // The pair in the expected eye line's frame (the image's own when that angle is 0).
  const double ca = std::cos(s.expected_angle_rad), sa = std::sin(s.expected_angle_rad);
  const double ix = left.centre_px.x - right.centre_px.x, iy = left.centre_px.y - right.centre_px.y;
  const double dx = ca * ix + sa * iy, dy = -sa * ix + ca * iy;
  if (!(dx > 0)) return std::nullopt;  // the subject's left eye lies ahead along the line (the image right)
  const double d = std::hypot(dx, dy);
  const double expected = s.expected_separation_px > 0 ? s.expected_separation_px : d;
  const double rel_change = std::abs(d - expected) / expected;
  if (rel_change > s.max_separation_change) return std::nullopt;
  if (d < s.min_separation_px || (s.max_separation_px > 0 && d > s.max_separation_px)) return std::nullopt;
  if (std::abs(dy) / dx > s.max_slope) return std::nullopt;
  return s.quality_weight * 0.5 * (left.quality + right.quality) - s.distance_weight * rel_change -
         s.horizontal_weight * std::abs(dy) / d + s.skin_weight * std::clamp(skin_between, 0.0, 1.0);
}

cv::Rect skin_strip_between(cv::Point2d l, cv::Point2d r) {
  const double d = cv::norm(l - r);
  const cv::Point2d a = r + 0.25 * (l - r), b = r + 0.75 * (l - r);
  const int h = std::max(1, int(std::lround(0.2 * d)));
  return {int(std::lround(std::min(a.x, b.x))), int(std::lround(0.5 * (a.y + b.y) - h / 2.0)),
          std::max(1, int(std::lround(std::abs(b.x - a.x)))), h};
}

double skin_between_eyes(const cv::Mat& bgr, const SkinModel& skin, cv::Point2d l, cv::Point2d r) {
  return skin.skin_fraction(bgr, skin_strip_between(l, r));
}

double skin_between_eyes(const cv::Mat& mask, cv::Point origin, cv::Point2d l, cv::Point2d r) {
  const cv::Rect strip = skin_strip_between(l, r);
  const cv::Rect inside = (strip - origin) & cv::Rect(0, 0, mask.cols, mask.rows);
  if (strip.area() <= 0 || mask.empty()) return 0.0;
  return inside.empty() ? 0.0 : double(cv::countNonZero(mask(inside))) / double(strip.area());
}

std::optional<EyePair> best_pair(const std::vector<EyeCandidate>& lefts, const std::vector<EyeCandidate>& rights,
                                 const std::function<double(cv::Point2d, cv::Point2d)>& skin_between,
                                 const PairScoring& scoring) {
  std::optional<EyePair> best;
  for (const auto& l : lefts)
    for (const auto& r : rights) {
      if (!(l.centre_px.x > r.centre_px.x)) continue;
      const double between = skin_between ? skin_between(l.centre_px, r.centre_px) : 1.0;
      const auto s = score_pair(l, r, between, scoring);
      if (s && (!best || *s > best->score)) best = EyePair{l, r, *s};
    }
  return best;
}

void match_eyes(const cv::Mat& bgr, const EyeTemplates& t, const EyeSearch& search,
                std::vector<EyeCandidate>& lefts, std::vector<EyeCandidate>& rights) {
  lefts.clear();
  rights.clear();
  if (bgr.empty() || bgr.type() != CV_8UC3 || !t.valid() || !(search.scale > 0)) return;
  const cv::Rect win = clip(search.window_px, bgr.size());
  if (win.empty()) return;
  cv::Mat work;
  // Working pixel (x, y) → source pixel; the identity of the resize when not turned.
  std::function<cv::Point2d(double, double)> to_source = [&](double x, double y) {
    return cv::Point2d{win.x + (x + 0.5) / search.scale - 0.5, win.y + (y + 0.5) / search.scale - 0.5};
  };
  if (search.angle_rad != 0) {
    // The window's size, turned about its centre; beyond the frame the border is replicated.
    const cv::Point2d c(search.window_px.x + (search.window_px.width - 1) / 2.0,
                        search.window_px.y + (search.window_px.height - 1) / 2.0);
    const cv::Size size(std::max(1, int(std::lround(search.window_px.width * search.scale))),
                        std::max(1, int(std::lround(search.window_px.height * search.scale))));
    work = turned_grey(bgr, c, search.scale, size, search.angle_rad, cv::BORDER_REPLICATE, nullptr);
    if (work.empty()) return;
    const double ca = std::cos(search.angle_rad), sa = std::sin(search.angle_rad), k = search.scale;
    const double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
    to_source = [=](double x, double y) {
      const double u = (x - cx) / k, v = (y - cy) / k;
      return cv::Point2d{c.x + ca * u - sa * v, c.y + sa * u + ca * v};
    };
  } else {
    cv::Mat g = grey_of(bgr(win));
    if (std::abs(search.scale - 1.0) < 1e-3) {
      work = g;
    } else {
      cv::resize(g, work, cv::Size(), search.scale, search.scale, search.scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
    }
  }
  auto run = [&](const cv::Mat& templ, std::vector<EyeCandidate>& out) {
    if (work.cols < templ.cols || work.rows < templ.rows) return;
    cv::Mat resp;
    const int band = int(std::lround(search.iris_band_per_es * t.eye_separation_px));
    if (band > 0 && 2 * band + 1 < templ.cols) {
      cv::Mat mask(templ.size(), CV_8UC1, cv::Scalar(255));
      mask.colRange(templ.cols / 2 - band, templ.cols / 2 + band + 1).setTo(0);
      cv::matchTemplate(work, templ, resp, cv::TM_CCOEFF_NORMED, mask);
      cv::patchNaNs(resp, -1.0);  // a flat patch under the mask has no correlation
    } else {
      cv::matchTemplate(work, templ, resp, cv::TM_CCOEFF_NORMED);
    }
    const int sep = std::max(2, templ.rows / 3);
    for (auto c : response_peaks(resp, search.candidates_per_eye, search.min_quality, sep, search.subpixel)) {
      // Template centre in working pixels → source pixels (pixel centres map as (x+0.5)/s−0.5).
      const double wx = c.centre_px.x + (templ.cols - 1) / 2.0, wy = c.centre_px.y + (templ.rows - 1) / 2.0;
      c.centre_px = to_source(wx, wy);
      out.push_back(c);
    }
  };
  run(t.left, lefts);
  run(t.right, rights);
}

cv::Point2d refine_eye_centre(const cv::Mat& bgr, cv::Point2d c, double es, double reach_per_es) {
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(es > 0)) return c;
  const double sigma = std::max(0.8, 0.05 * es);
  const int reach = std::max(1, int(std::lround(reach_per_es * es)));
  const int pad = int(std::ceil(3 * sigma));
  const cv::Rect roi(int(std::lround(c.x)) - reach - pad, int(std::lround(c.y)) - reach - pad, 2 * (reach + pad) + 1,
                     2 * (reach + pad) + 1);
  if (clip(roi, bgr.size()) != roi) return c;
  cv::Mat g = grey_of(bgr(roi)), b;
  cv::GaussianBlur(g, b, cv::Size(), sigma);
  cv::Point p;
  cv::minMaxLoc(b(cv::Rect(pad, pad, 2 * reach + 1, 2 * reach + 1)), nullptr, nullptr, &p, nullptr);
  return {double(roi.x + pad + p.x), double(roi.y + pad + p.y)};
}

CascadeEyeDetector::CascadeEyeDetector(const std::string& dir) {
  auto load = [&](cv::CascadeClassifier& c, const char* name) {
    const auto path = std::filesystem::path(dir) / name;
    bool ok = false;
    try {
      ok = c.load(path.string());
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok) throw faceover::Error("tracker: cannot load Haar cascade " + path.string() + " (package opencv-data)");
  };
  load(face_, "haarcascade_frontalface_default.xml");
  load(left_eye_, "haarcascade_lefteye_2splits.xml");
  load(right_eye_, "haarcascade_righteye_2splits.xml");
}

cv::Point2d locate_eye_centre(const cv::Mat& bgr, cv::Point2d rough, double es, const EyeCentreSearch& s) {
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(es > 0) || !(s.working_es_px > 0)) return rough;
  const double k = s.working_es_px / es;
  // Gradients are gathered over the candidate window plus an iris radius (~0.1 ES) each way.
  const double pad = 0.12 * es + 2.0 / k;
  const cv::Rect roi(int(std::floor(rough.x - s.half_width_per_es * es - pad)), int(std::floor(rough.y - s.up_per_es * es - pad)),
                     int(std::ceil(2 * (s.half_width_per_es * es + pad))) + 1,
                     int(std::ceil((s.up_per_es + s.down_per_es) * es + 2 * pad)) + 1);
  if (clip(roi, bgr.size()) != roi || roi.width < 4 || roi.height < 4) return rough;
  cv::Mat g = grey_of(bgr(roi)), w;
  cv::resize(g, w, cv::Size(), k, k, k < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::Mat f, smooth, gx, gy, mag;
  w.convertTo(f, CV_32F);
  cv::GaussianBlur(f, smooth, cv::Size(), 0.8);
  cv::Sobel(smooth, gx, CV_32F, 1, 0, 3);
  cv::Sobel(smooth, gy, CV_32F, 0, 1, 3);
  cv::magnitude(gx, gy, mag);
  cv::Scalar mean, sd;
  cv::meanStdDev(mag, mean, sd);
  // Timm & Barth's dynamic threshold: only gradients stronger than mean + 0.3 σ vote.
  const float thr = float(mean[0] + 0.3 * sd[0]);
  struct Vote {
    float x, y, ux, uy;
  };
  std::vector<Vote> votes;
  for (int y = 0; y < mag.rows; ++y)
    for (int x = 0; x < mag.cols; ++x) {
      const float m = mag.at<float>(y, x);
      if (m > thr && m > 1e-3f) votes.push_back({float(x), float(y), gx.at<float>(y, x) / m, gy.at<float>(y, x) / m});
    }
  if (votes.empty()) return rough;
  cv::Mat dark;
  cv::GaussianBlur(f, dark, cv::Size(), std::max(1.0, 0.04 * s.working_es_px));
  // Candidates: the window without the padding, in working pixels.
  const int cx0 = int(std::lround(pad * k)), cy0 = cx0;
  const int cx1 = std::min(mag.cols - 1, cx0 + int(std::lround(2 * s.half_width_per_es * es * k)));
  const int cy1 = std::min(mag.rows - 1, cy0 + int(std::lround((s.up_per_es + s.down_per_es) * es * k)));
  double best = -1;
  cv::Point bp(-1, -1);
  cv::Mat scores(cy1 - cy0 + 1, cx1 - cx0 + 1, CV_32F, cv::Scalar(0));
  for (int y = cy0; y <= cy1; ++y)
    for (int x = cx0; x <= cx1; ++x) {
      double acc = 0;
      for (const Vote& v : votes) {
        const float dx = v.x - float(x), dy = v.y - float(y);
        const float n2 = dx * dx + dy * dy;
        if (n2 <= 0) continue;
        const float dot = (dx * v.ux + dy * v.uy) / std::sqrt(n2);
        if (dot > 0) acc += double(dot) * dot;
      }
      const double score = acc * (255.0 - dark.at<float>(y, x));
      scores.at<float>(y - cy0, x - cx0) = float(score);
      if (score > best) {
        best = score;
        bp = {x, y};
      }
    }
  if (bp.x < 0) return rough;
  cv::Point2d c(bp.x, bp.y);
  if (s.subpixel) {
    // The vertex of a parabola through the best score and its neighbours: the grid step is
    // 1/60 ES, and its rounding alone moves the eye line by up to ±1° of roll.
    const int sx = bp.x - cx0, sy = bp.y - cy0;
    if (sx > 0 && sx < scores.cols - 1)
      c.x += parabolic_offset(scores.at<float>(sy, sx - 1), scores.at<float>(sy, sx), scores.at<float>(sy, sx + 1));
    if (sy > 0 && sy < scores.rows - 1)
      c.y += parabolic_offset(scores.at<float>(sy - 1, sx), scores.at<float>(sy, sx), scores.at<float>(sy + 1, sx));
  }
  return {roi.x + (c.x + 0.5) / k - 0.5, roi.y + (c.y + 0.5) / k - 0.5};
}

std::optional<double> eye_opening_shift(const cv::Mat& bgr, const SkinModel& skin, cv::Point2d iris, cv::Point2d a,
                                        double es, const EyeOpeningSearch& s) {
  if (!skin.ready() || bgr.empty() || bgr.type() != CV_8UC3 || !(es > 0) || !(s.working_es_px > 0)) return std::nullopt;
  const double an = cv::norm(a);
  if (!(an > 0)) return std::nullopt;
  a *= 1.0 / an;
  const double k = s.working_es_px / es;
  const int half_w = std::max(2, int(std::lround(s.half_length_per_es * s.working_es_px)));
  const int half_h = std::max(1, int(std::lround(s.half_height_per_es * s.working_es_px)));
  // The threshold is read on a taller band (lids, skin above and below) than the columns.
  const int half_h_thr = std::max(half_h + 2, int(std::lround(s.threshold_half_height_per_es * s.working_es_px)));
  const EyeLineBand frame{iris, a, k, cv::Point2d(half_w, half_h_thr), cv::Size(2 * half_w + 1, 2 * half_h_thr + 1)};
  // The band's corners must lie in the frame: a replicated border would read as skin or not.
  if (!frame.inside(bgr.size())) return std::nullopt;
  const cv::Mat band = frame.resample(bgr);
  // Each pixel's distance to the actor's skin; split by Otsu into skin and not-skin, so
  // the split follows the light on this eye rather than the sample's fixed spread.
  cv::Mat dist(band.size(), CV_8U);
  for (int y = 0; y < band.rows; ++y)
    for (int x = 0; x < band.cols; ++x)
      dist.at<uchar>(y, x) = cv::saturate_cast<uchar>(skin.distance(band.at<cv::Vec3b>(y, x)));
  cv::Mat non_skin;
  cv::threshold(dist, non_skin, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  cv::Mat non_skin_cols;
  cv::reduce(non_skin(cv::Rect(0, half_h_thr - half_h, band.cols, 2 * half_h + 1)) != 0, non_skin_cols, 0, cv::REDUCE_SUM,
             CV_32S);
  auto opening = [&](int u) { return non_skin_cols.at<int>(0, u) / 255 >= s.min_column_px; };
  int start = -1;
  for (int d = 0; d <= 2 && start < 0; ++d)
    for (int u : {half_w - d, half_w + d})
      if (start < 0 && opening(u)) start = u;
  if (start < 0) return std::nullopt;
  // Extend both ways, crossing one-column gaps (a glint, a lash's end).
  auto extend = [&](int step) {
    int u = start, last = start;
    while (true) {
      const int next = u + step;
      if (next < 0 || next >= band.cols) return -1;  // reached the band's end: no corner seen
      if (opening(next)) {
        last = u = next;
      } else if (next + step >= 0 && next + step < band.cols && opening(next + step)) {
        last = u = next + step;
      } else {
        return last;
      }
    }
  };
  const int lo = extend(-1), hi = extend(+1);
  if (lo < 0 || hi < 0) return std::nullopt;
  if (hi - lo + 1 < s.min_length_per_es * s.working_es_px) return std::nullopt;
  const double shift = (0.5 * (lo + hi) - half_w) / s.working_es_px;
  return std::clamp(shift, -s.max_shift_per_es, s.max_shift_per_es);
}

std::optional<double> conjugate_gaze_shift(std::optional<double> l, std::optional<double> r, double max_disagreement) {
  if (!l || !r || !(std::abs(*l - *r) <= max_disagreement)) return std::nullopt;
  return 0.5 * (*l + *r);
}

CascadeFace face_box_eye_guess(cv::Rect face_px) {
  const double w = face_px.width;
  const double y = face_px.y + 0.40 * w;
  return CascadeFace{face_px, {face_px.x + 0.69 * w, y}, {face_px.x + 0.31 * w, y}};
}

CascadeFace eyes_from_face_box(const cv::Mat& bgr, cv::Rect face_px, bool gradient_centres) {
  CascadeFace eyes = face_box_eye_guess(face_px);
  const double d = cv::norm(eyes.left_eye_px - eyes.right_eye_px);
  if (!gradient_centres) {
    eyes.left_eye_px = refine_eye_centre(bgr, eyes.left_eye_px, d, 0.2);
    eyes.right_eye_px = refine_eye_centre(bgr, eyes.right_eye_px, d, 0.2);
    return eyes;
  }
  EyeCentreSearch s;
  s.half_width_per_es = 0.15;
  s.up_per_es = 0.2;
  s.down_per_es = 0.2;
  eyes.left_eye_px = locate_eye_centre(bgr, eyes.left_eye_px, d, s);
  eyes.right_eye_px = locate_eye_centre(bgr, eyes.right_eye_px, d, s);
  return eyes;
}

namespace {
// The face cascade over `area` of `bgr` scaled by fs (≤ 1), boxes of min_px … max_px at
// that scale (min_px 0 = a tenth of the scaled width, at least 24; max_px 0 = any) in steps
// of `scale_step`, back in source pixels, largest first.
std::vector<cv::Rect> cascade_faces(cv::CascadeClassifier& face, const cv::Mat& bgr, cv::Rect area, double fs, int min_px,
                                    int max_px, double scale_step) {
  std::vector<cv::Rect> out;
  cv::Mat g = grey_of(bgr(area)), small;
  if (fs < 1.0)
    cv::resize(g, small, cv::Size(), fs, fs, cv::INTER_AREA);
  else
    small = g;
  if (min_px <= 0) min_px = std::max(24, small.cols / 10);
  if (small.cols < min_px || small.rows < min_px) return out;
  cv::equalizeHist(small, small);
  std::vector<cv::Rect> found;
  face.detectMultiScale(small, found, scale_step, 4, 0, cv::Size(min_px, min_px), cv::Size(max_px, max_px));
  std::sort(found.begin(), found.end(), [](const cv::Rect& a, const cv::Rect& b) { return a.area() > b.area(); });
  for (const auto& f : found)
    out.emplace_back(area.x + int(f.x / fs), area.y + int(f.y / fs), int(f.width / fs), int(f.height / fs));
  return out;
}
}  // namespace

std::vector<cv::Rect> CascadeEyeDetector::faces(const cv::Mat& bgr, cv::Rect search_px) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  const cv::Rect area = search_px.empty() ? cv::Rect(0, 0, bgr.cols, bgr.rows) : clip(search_px, bgr.size());
  if (area.width < 24 || area.height < 24) return {};
  // Faces are searched at <= 400 px width: the cascade's cost grows with the pixel count
  // and a close-up face stays far above its 24 px minimum.
  return cascade_faces(face_, bgr, area, std::min(1.0, 400.0 / area.width), 0, 0, 1.1);
}

std::vector<cv::Rect> CascadeEyeDetector::faces_sized(const cv::Mat& bgr, double min_width_px, double max_width_px) {
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(min_width_px > 0) || !(max_width_px >= min_width_px)) return {};
  const cv::Rect area(0, 0, bgr.cols, bgr.rows);
  const double fs = std::min({1.0, 400.0 / area.width, 24.0 / min_width_px});
  const int min_px = std::max(24, int(std::lround(min_width_px * fs)));
  // Scale steps of 1.2 rather than faces()' 1.1: half the cascade passes, for a look that
  // runs while tracking.
  return cascade_faces(face_, bgr, area, fs, min_px, std::max(min_px, int(std::lround(max_width_px * fs))), 1.2);
}

std::optional<CascadeFace> CascadeEyeDetector::eyes_in(const cv::Mat& bgr, cv::Rect f, bool gradient_centres) {
  // Eyes in the upper half of the face, one cascade per side, at a face width of
  // ~160 px (the 2splits cascades need eyes of ~20 px and more).
  const cv::Rect upper = clip(cv::Rect(f.x, f.y + f.height / 5, f.width, f.height * 2 / 5), bgr.size());
  if (upper.empty()) return std::nullopt;
  const double es = 160.0 / f.width;
  cv::Mat ug = grey_of(bgr(upper)), u;
  cv::resize(ug, u, cv::Size(), es, es, es < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::equalizeHist(u, u);
  auto find = [&](cv::CascadeClassifier& c, cv::Rect half) -> std::optional<cv::Point2d> {
    std::vector<cv::Rect> eyes;
    c.detectMultiScale(u(half), eyes, 1.05, 3, 0, cv::Size(18, 12));
    if (eyes.empty()) return std::nullopt;
    // The largest detection; its centre, back in source pixels.
    const auto e = *std::max_element(eyes.begin(), eyes.end(), [](auto& a, auto& b) { return a.area() < b.area(); });
    const double cx = half.x + e.x + e.width / 2.0, cy = half.y + e.y + e.height / 2.0;
    return cv::Point2d(upper.x + cx / es, upper.y + cy / es);
  };
  const cv::Rect image_left(0, 0, u.cols / 2, u.rows), image_right(u.cols / 2, 0, u.cols - u.cols / 2, u.rows);
  // The subject's right eye is on the image's left.
  auto right = find(right_eye_, image_left);
  if (!right) right = find(left_eye_, image_left);
  auto left = find(left_eye_, image_right);
  if (!left) left = find(right_eye_, image_right);
  if (!left || !right) return std::nullopt;
  const double d = cv::norm(*left - *right);
  if (gradient_centres) {
    EyeCentreSearch s;
    s.down_per_es = 0.35;
    return CascadeFace{f, locate_eye_centre(bgr, *left, d, s), locate_eye_centre(bgr, *right, d, s)};
  }
  return CascadeFace{f, refine_eye_centre(bgr, *left, d), refine_eye_centre(bgr, *right, d)};
}

std::optional<CascadeFace> CascadeEyeDetector::detect(const cv::Mat& bgr, cv::Rect search_px, bool gradient_centres,
                                                      bool face_box_eyes) {
  const std::vector<cv::Rect> found = faces(bgr, search_px);
  for (const auto& f : found)
    if (auto face = eyes_in(bgr, f, gradient_centres)) return face;
  if (face_box_eyes && !found.empty()) return eyes_from_face_box(bgr, found.front(), gradient_centres);
  return std::nullopt;
}

std::vector<CascadeFace> CascadeEyeDetector::detect_all(const cv::Mat& bgr, cv::Rect search_px, bool gradient_centres,
                                                        bool face_box_eyes) {
  return eyes_of(bgr, faces(bgr, search_px), gradient_centres, face_box_eyes);
}

std::vector<CascadeFace> CascadeEyeDetector::eyes_of(const cv::Mat& bgr, const std::vector<cv::Rect>& faces_px,
                                                     bool gradient_centres, bool face_box_eyes) {
  std::vector<CascadeFace> out;
  for (const auto& f : faces_px) {
    if (auto face = eyes_in(bgr, f, gradient_centres)) out.push_back(*face);
    else if (face_box_eyes) out.push_back(eyes_from_face_box(bgr, f, gradient_centres));
  }
  return out;
}

}  // namespace faceover::tracker
