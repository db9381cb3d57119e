#include "faceover/tracker/brows.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "faceover/tracker/eyes.h"

namespace faceover::tracker {
std::optional<double> brow_height_per_es(const cv::Mat& bgr, cv::Point2d iris, cv::Point2d a, double es,
                                         const BrowSearch& s) {
  if (bgr.empty() || (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1) || !(es > 0) || !(s.working_es_px > 0) ||
      !(s.far_per_es > s.near_per_es))
    return std::nullopt;
  const double an = cv::norm(a);
  if (!(an > 0)) return std::nullopt;
  a *= 1.0 / an;
  const double k = s.working_es_px / es;
  const int half_w = std::max(1, int(std::lround(s.half_width_per_es * s.working_es_px)));
  // Rows beyond both ends of the search, so the blur and the derivative see real pixels there.
  const int pad = 3 + int(std::ceil(3 * s.blur_sigma_per_es * s.working_es_px));
  const double far_px = s.far_per_es * s.working_es_px + pad, near_px = s.near_per_es * s.working_es_px - pad;
  const int rows = int(std::floor(far_px - near_px)) + 1;
  // Row v lies far_px − v working pixels above the iris. The band's corners must lie in the
  // frame: a replicated border would make a step of its own.
  const EyeLineBand frame{iris, a, k, cv::Point2d(half_w, far_px), cv::Size(2 * half_w + 1, rows)};
  if (!frame.inside(bgr.size())) return std::nullopt;
  cv::Mat band = frame.resample(bgr);
  if (band.channels() == 3) cv::cvtColor(band, band, cv::COLOR_BGR2GRAY);
  band.convertTo(band, CV_32F);
  const double sigma = s.blur_sigma_per_es * s.working_es_px;
  if (sigma > 0.3) cv::GaussianBlur(band, band, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  cv::Mat dy, profile;
  // + where the band gets lighter downwards (towards the eye): dark brow above, skin below.
  cv::Sobel(band, dy, CV_32F, 0, 1, 3);
  cv::reduce(dy, profile, 1, cv::REDUCE_AVG);
  int best = -1;
  float best_v = 0;
  for (int v = pad; v <= rows - 1 - pad; ++v) {
    const float p = profile.at<float>(v, 0);
    if (best < 0 || p > best_v) {
      best = v;
      best_v = p;
    }
  }
  // Sobel's 3-tap derivative is 8× the grey step per pixel.
  if (best < 0 || best_v < 8 * s.min_step) return std::nullopt;
  const double sub = best + parabolic_offset(profile.at<float>(best - 1, 0), best_v, profile.at<float>(best + 1, 0));
  return (far_px - sub) / s.working_es_px;
}

BrowTracker::BrowTracker(BrowRule rule)
    : rule_(rule),
      raise_(rule.raise_on_per_es, rule.raise_off_per_es),
      lower_(rule.lower_on_per_es, rule.lower_off_per_es) {}

BrowReading BrowTracker::push(std::optional<double> left, std::optional<double> right) {
  BrowReading r = last_;
  r.measured = false;
  if (!left || !right) return r;
  if (!neutral_) set_neutral(*left, *right);
  r.measured = r.calibrated = true;
  r.raise_per_es = 0.5 * ((*left - neutral_->x) + (*right - neutral_->y));
  r.au2 = raise_.push(r.raise_per_es);
  // Lowering is a raise below zero: the same hysteresis on the negated value.
  r.au4 = lower_.push(-r.raise_per_es);
  last_ = r;
  return r;
}

}  // namespace faceover::tracker
