#include "faceover/tracker/skin.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace faceover::tracker {
namespace {

// BT.601 full range, as cv::COLOR_BGR2YCrCb computes it; kept per pixel so that a
// classifier query on one pixel does not allocate a Mat.
cv::Vec3d to_ycbcr(const cv::Vec3b& bgr) {
  const cv::Mat one(1, 1, CV_8UC3, const_cast<uchar*>(bgr.val));
  cv::Mat out;
  cv::cvtColor(one, out, cv::COLOR_BGR2YCrCb);
  const auto v = out.at<cv::Vec3b>(0, 0);
  return {double(v[0]), double(v[2]), double(v[1])};  // Y', Cb, Cr
}

}  // namespace

bool passes_skin_prefilter(const cv::Vec3b& bgr) { return bgr[2] > bgr[1] && bgr[2] > bgr[0]; }

SkinModel::SkinModel(cv::Vec3d mean_ycbcr, double max_distance, double luma_weight)
    : mean_(mean_ycbcr), max_distance_(max_distance), luma_weight_(luma_weight), ready_(max_distance > 0) {}

SkinModel SkinModel::sample(const cv::Mat& bgr, cv::Rect region, double luma_weight, double spread_k,
                            double min_distance, int min_pixels) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  region &= cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (region.empty()) return {};
  cv::Mat ycrcb;
  cv::cvtColor(bgr(region), ycrcb, cv::COLOR_BGR2YCrCb);
  cv::Mat keep(region.size(), CV_8UC1);
  for (int y = 0; y < region.height; ++y)
    for (int x = 0; x < region.width; ++x)
      keep.at<uchar>(y, x) = passes_skin_prefilter(bgr(region).at<cv::Vec3b>(y, x)) ? 255 : 0;
  const int n = cv::countNonZero(keep);
  if (n < min_pixels) return {};
  const cv::Scalar m = cv::mean(ycrcb, keep);
  SkinModel model({m[0], m[2], m[1]}, 1.0, luma_weight);
  double sum_sq = 0;
  for (int y = 0; y < region.height; ++y)
    for (int x = 0; x < region.width; ++x)
      if (keep.at<uchar>(y, x)) {
        const cv::Vec3b v = ycrcb.at<cv::Vec3b>(y, x);  // Y', Cr, Cb
        const double dy = luma_weight * (v[0] - m[0]), dr = v[1] - m[1], db = v[2] - m[2];
        sum_sq += dy * dy + dr * dr + db * db;
      }
  model.max_distance_ = std::max(min_distance, spread_k * std::sqrt(sum_sq / n));
  return model;
}

double SkinModel::distance(const cv::Vec3b& bgr) const {
  const cv::Vec3d v = to_ycbcr(bgr);
  const double dy = luma_weight_ * (v[0] - mean_[0]), db = v[1] - mean_[1], dr = v[2] - mean_[2];
  return std::sqrt(dy * dy + db * db + dr * dr);
}

bool SkinModel::is_skin(const cv::Vec3b& bgr) const { return !ready_ || distance(bgr) <= max_distance_; }

cv::Mat SkinModel::mask(const cv::Mat& bgr, cv::Rect region) const {
  region &= cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (region.empty() || bgr.type() != CV_8UC3) return {};
  if (!ready_) return cv::Mat(region.size(), CV_8UC1, cv::Scalar(255));
  // Vectorised form of distance(): weighted squared distance per pixel in float.
  cv::Mat ycrcb, f;
  cv::cvtColor(bgr(region), ycrcb, cv::COLOR_BGR2YCrCb);
  ycrcb.convertTo(f, CV_32FC3);
  cv::subtract(f, cv::Scalar(mean_[0], mean_[2], mean_[1]), f);
  cv::multiply(f, cv::Scalar(luma_weight_, 1.0, 1.0), f);
  cv::Mat sq;
  cv::multiply(f, f, sq);
  cv::Mat chans[3];
  cv::split(sq, chans);
  cv::Mat d2 = chans[0] + chans[1] + chans[2];
  cv::Mat out;
  cv::compare(d2, max_distance_ * max_distance_, out, cv::CMP_LE);
  return out;
}

double SkinModel::skin_fraction(const cv::Mat& bgr, cv::Rect region) const {
  const cv::Mat m = mask(bgr, region);
  if (m.empty()) return 0.0;
  return double(cv::countNonZero(m)) / double(m.total());
}

}  // namespace faceover::tracker
