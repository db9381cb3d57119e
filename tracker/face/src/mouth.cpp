#include "faceover/tracker/mouth.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace faceover::tracker {

bool lyons_inside_mouth(int r, int g, int b) {
  // m = (r+g+b)/3 compared without rounding: m < 70 ⇔ r+g+b < 210, g < m ⇔ 3g < r+g+b.
  const int sum = r + g + b;
  return sum < 210 && 3 * g < sum;
}

bool lyons_inside_mouth_scaled(int r, int g, int b, double gain) {
  const int sum = r + g + b;
  return double(sum) * gain < 210.0 && 3 * g < sum;
}

cv::Vec2i peak_bounds_containing(const std::vector<int>& dist, double mean_bin, int floor) {
  const int n = int(dist.size());
  if (n == 0) return {-1, -1};
  int start = std::clamp(int(std::lround(mean_bin)), 0, n - 1);
  if (dist[start] <= floor) {
    int best = -1;
    for (int d = 1; d < n && best < 0; ++d) {
      if (start - d >= 0 && dist[start - d] > floor) best = start - d;
      else if (start + d < n && dist[start + d] > floor) best = start + d;
    }
    if (best < 0) return {-1, -1};
    start = best;
  }
  int lo = start, hi = start;
  while (lo > 0 && dist[lo - 1] > floor) --lo;
  while (hi < n - 1 && dist[hi + 1] > floor) ++hi;
  return {lo, hi};
}

MouthMeasurement measure_mouth(const cv::Mat& bgr, cv::Rect region, double es, const MouthThresholds& t) {
  MouthMeasurement out;
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(es > 0)) return out;
  region &= cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (region.width < 3 || region.height < 3) return out;
  const cv::Mat roi = bgr(region);
  double gain = 1.0;
  if (t.normalise_to_m > 0) {
    // Median of m over the region from its histogram.
    std::vector<int> hist(256, 0);
    for (int y = 0; y < roi.rows; ++y) {
      const auto* p = roi.ptr<cv::Vec3b>(y);
      for (int x = 0; x < roi.cols; ++x) ++hist[size_t((p[x][0] + p[x][1] + p[x][2]) / 3)];
    }
    const std::size_t half = roi.total() / 2;
    std::size_t acc = 0;
    int median = 0;
    while (median < 255 && (acc += size_t(hist[size_t(median)])) <= half) ++median;
    gain = t.normalise_to_m / std::max(1, median);
  }
  cv::Mat inside(region.size(), CV_8UC1);
  for (int y = 0; y < roi.rows; ++y) {
    const auto* p = roi.ptr<cv::Vec3b>(y);
    auto* q = inside.ptr<uchar>(y);
    for (int x = 0; x < roi.cols; ++x) q[x] = lyons_inside_mouth_scaled(p[x][2], p[x][1], p[x][0], gain) ? 255 : 0;
  }
  // Fig. 7: a single dilate and erode.
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::dilate(inside, inside, k);
  cv::erode(inside, inside, k);
  out.inside_mask = inside;
  out.pixel_count = cv::countNonZero(inside);
  if (out.pixel_count == 0) return out;
  std::vector<int> cols(size_t(roi.cols), 0), rows(size_t(roi.rows), 0);
  double sx = 0, sy = 0;
  for (int y = 0; y < roi.rows; ++y) {
    const auto* q = inside.ptr<uchar>(y);
    for (int x = 0; x < roi.cols; ++x)
      if (q[x]) {
        ++cols[size_t(x)];
        ++rows[size_t(y)];
        sx += x;
        sy += y;
      }
  }
  const double mx = sx / out.pixel_count, my = sy / out.pixel_count;
  auto floor_of = [&](const std::vector<int>& d) {
    return int(std::floor(t.peak_floor_fraction * *std::max_element(d.begin(), d.end())));
  };
  const cv::Vec2i bx = peak_bounds_containing(cols, mx, floor_of(cols));
  const cv::Vec2i by = peak_bounds_containing(rows, my, floor_of(rows));
  out.found = true;
  out.mean_px = {region.x + mx, region.y + my};
  out.bounds_px = cv::Rect(region.x + bx[0], region.y + by[0], bx[1] - bx[0] + 1, by[1] - by[0] + 1);
  out.width = out.bounds_px.width / es;
  out.height = out.bounds_px.height / es;
  // Fig. 7 feedback: per column, the top- and bottom-most pixels, dilated once.
  cv::Mat outline = cv::Mat::zeros(inside.size(), CV_8UC1);
  for (int x = 0; x < inside.cols; ++x) {
    int top = -1, bottom = -1;
    for (int y = 0; y < inside.rows; ++y)
      if (inside.at<uchar>(y, x)) {
        if (top < 0) top = y;
        bottom = y;
      }
    if (top >= 0) {
      outline.at<uchar>(top, x) = 255;
      outline.at<uchar>(bottom, x) = 255;
    }
  }
  cv::dilate(outline, outline, k);
  out.outline_mask = outline;
  out.open = out.height >= t.open_height;
  out.au26 = out.height >= t.jaw_drop_height ? 1.f : 0.f;
  out.au20 = out.width >= t.stretch_width ? 1.f : 0.f;
  const bool pucker = out.width < t.pucker_max_width && out.height >= t.pucker_min_height &&
                      out.height / std::max(out.width, 1e-9) >= t.pucker_min_aspect;
  out.au16 = pucker ? 1.f : 0.f;
  auto ramp = [](double v, double at) { return float(std::clamp(v / (2.0 * at), 0.0, 1.0)); };
  out.au26_intensity = ramp(out.height, t.jaw_drop_height);
  out.au20_intensity = ramp(out.width, t.stretch_width);
  out.au16_intensity = pucker ? ramp(out.height / std::max(out.width, 1e-9), t.pucker_min_aspect) : 0.f;
  return out;
}

}  // namespace faceover::tracker
