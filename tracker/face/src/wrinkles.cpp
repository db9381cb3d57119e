#include "faceover/tracker/wrinkles.h"

#include <opencv2/imgproc.hpp>

namespace faceover::tracker {

double wrinkle_score(const cv::Mat& bgr, cv::Rect region, double scale, bool normalise_illumination) {
  if (bgr.empty() || (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1) || !(scale > 0)) return 0.0;
  region &= cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (region.width < 3 || region.height < 3) return 0.0;
  cv::Mat g;
  if (bgr.channels() == 3)
    cv::cvtColor(bgr(region), g, cv::COLOR_BGR2GRAY);
  else
    g = bgr(region);
  if (std::abs(scale - 1.0) > 1e-3)
    cv::resize(g, g, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (g.cols < 3 || g.rows < 3) return 0.0;
  cv::Mat f;
  g.convertTo(f, CV_32F);
  if (normalise_illumination) {
    const double m = cv::mean(f)[0];
    if (m > 1e-6) f *= 128.0 / m;
  }
  cv::Mat dx, dy;
  cv::Sobel(f, dx, CV_32F, 1, 0, 3);
  cv::Sobel(f, dy, CV_32F, 0, 1, 3);
  return cv::mean(cv::abs(dx))[0] + cv::mean(cv::abs(dy))[0];
}

double update_threshold(double t, double mean_score, double c, double beta) {
  return (mean_score + c > t) ? mean_score + c : t * beta;
}

WrinkleDetector::WrinkleDetector(double initial_threshold, double c, double beta, std::size_t interval)
    : threshold_(initial_threshold), c_(c), beta_(beta), interval_(interval) {}

bool WrinkleDetector::push(double score) {
  const bool active = score > threshold_;
  if (interval_ == 0) return active;
  sum_ += score;
  if (++count_ >= interval_) {
    threshold_ = update_threshold(threshold_, sum_ / double(count_), c_, beta_);
    sum_ = 0;
    count_ = 0;
  }
  return active;
}

}  // namespace faceover::tracker
