#include "faceover/tracker/mouth.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "faceover/tracker/eyes.h"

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

MouthThresholdPair calibrate_mouth(double neutral_height, const MouthCalibrationRule& r) {
  const double open = std::max(r.min_open, std::max(0.0, neutral_height) + r.open_margin);
  return {open, std::max(1e-3, open - r.hysteresis)};
}

LipCorners find_lip_corners(const cv::Mat& bgr, cv::Point2d right_eye, cv::Point2d left_eye, const LipCornerSearch& s) {
  LipCorners out;
  const double es = cv::norm(left_eye - right_eye);
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(es >= 2) || !(s.px_per_es > 0)) return out;
  const cv::Point2d along = (left_eye - right_eye) * (1.0 / es), across(-along.y, along.x);
  const cv::Point2d bridge = 0.5 * (left_eye + right_eye);
  const int w = std::max(8, int(std::lround((s.along_max - s.along_min) * s.px_per_es)));
  const int h = std::max(4, int(std::lround((s.below_max - s.below_min) * s.px_per_es)));
  // Band pixel (0, 0) is along_min ES across the bridge and below_min ES below it.
  const EyeLineBand frame{bridge + (along * s.along_min + across * s.below_min) * es, along, s.px_per_es / es, {},
                          cv::Size(w, h)};
  // Only the band's source is converted to grey (a 1080p frame's whole grey image would
  // cost more than the rest of this stage).
  const cv::Rect roi = frame.source_rect(bgr.size());
  if (roi.width < 2 || roi.height < 2) return out;
  cv::Mat grey;
  cv::cvtColor(bgr(roi), grey, cv::COLOR_BGR2GRAY);
  cv::Mat band = frame.resample(grey, roi.tl());
  band.convertTo(band, CV_32F);
  if (s.blur_px > 0) cv::GaussianBlur(band, band, {0, 0}, s.blur_px);
  // Per column: the median grey (the skin's level there) — the band is mostly skin.
  cv::Mat columns = band.t();
  std::vector<float> median(static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x) {
    std::vector<float> c(columns.ptr<float>(x), columns.ptr<float>(x) + h);
    std::nth_element(c.begin(), c.begin() + h / 2, c.end());
    median[size_t(x)] = c[size_t(h / 2)];
  }
  // The darkest row of the middle columns' mean starts the line.
  const int mid = w / 2, half = std::max(1, int(std::lround(s.centre_half_width * s.px_per_es)));
  cv::Mat centre;
  cv::reduce(band.colRange(std::max(0, mid - half), std::min(w, mid + half + 1)), centre, 1, cv::REDUCE_AVG);
  cv::Point dark;
  double dark_grey = 0;
  cv::minMaxLoc(centre, &dark_grey, nullptr, &dark, nullptr);
  std::vector<float> mid_median(median.begin() + std::max(0, mid - half), median.begin() + std::min(w, mid + half + 1));
  std::nth_element(mid_median.begin(), mid_median.begin() + mid_median.size() / 2, mid_median.end());
  const double centre_depth = mid_median[mid_median.size() / 2] - dark_grey;
  if (!(centre_depth > s.min_depth_grey)) return out;
  const double level = s.depth_fraction * centre_depth;
  // The darkest grey within ±follow_rows of `row` in column x, and its row.
  const auto line_at = [&](int x, int row) {
    const int lo = std::max(0, row - s.follow_rows), hi = std::min(h - 1, row + s.follow_rows);
    int best = lo;
    for (int y = lo + 1; y <= hi; ++y)
      if (band.at<float>(y, x) < band.at<float>(best, x)) best = y;
    return std::pair<int, double>{best, median[size_t(x)] - band.at<float>(best, x)};
  };
  double ends[2] = {0, 0};
  int end_rows[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    const int dir = side == 0 ? -1 : 1;
    int row = dark.y, last = mid, gap = 0;
    double last_depth = centre_depth;
    for (int x = mid + dir; x > 0 && x < w - 1; x += dir) {
      const auto [r, depth] = line_at(x, row);
      if (depth >= level) {
        row = r;
        last = x;
        last_depth = depth;
        gap = 0;
      } else if (++gap > s.gap_columns) {
        break;
      }
    }
    const int next = last + dir;
    if (next <= 0 || next >= w - 1) return out;  // ran to the band's end: no corner seen
    const double next_depth = line_at(next, row).second;
    const double t = std::clamp((last_depth - level) / std::max(1e-6, last_depth - next_depth), 0.0, 1.0);
    ends[side] = last + dir * t;
    end_rows[side] = row;
  }
  out.found = true;
  out.right_px = frame.to_frame({ends[0], double(end_rows[0])});
  out.left_px = frame.to_frame({ends[1], double(end_rows[1])});
  out.width = (ends[1] - ends[0]) / s.px_per_es;
  return out;
}

MouthMeasurement measure_mouth(const cv::Mat& bgr, cv::Rect region, double es, const MouthThresholds& t) {
  MouthMeasurement out;
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(es > 0)) return out;
  region &= cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (region.width < 3 || region.height < 3) return out;
  const cv::Mat roi = bgr(region);
  // sum = r + g + b (so m = sum/3) and 3g, as 16-bit planes.
  cv::Mat ch[3], b16, g16, r16;
  cv::split(roi, ch);
  ch[0].convertTo(b16, CV_16S);
  ch[1].convertTo(g16, CV_16S);
  ch[2].convertTo(r16, CV_16S);
  const cv::Mat sum = b16 + g16 + r16;
  double gain = 1.0;
  if (t.normalise_to_m > 0) {
    // Median of m = sum/3 over the region, from its histogram.
    cv::Mat m8;
    sum.convertTo(m8, CV_8U, 1.0 / 3.0);
    const int channels[] = {0}, hist_size[] = {256};
    const float range[] = {0, 256};
    const float* ranges[] = {range};
    cv::Mat hist;
    cv::calcHist(&m8, 1, channels, cv::Mat(), hist, 1, hist_size, ranges);
    const double half = 0.5 * double(roi.total());
    double acc = 0;
    int median = 0;
    while (median < 255 && (acc += hist.at<float>(median)) <= half) ++median;
    gain = t.normalise_to_m / std::max(1, median);
  }
  // Lyons: m·gain < 70 ⇔ sum < 210/gain; g < m ⇔ 3g < sum.
  cv::Mat dark, green_low, inside;
  cv::compare(sum, 210.0 / gain, dark, cv::CMP_LT);
  cv::compare(g16 * 3, sum, green_low, cv::CMP_LT);
  cv::bitwise_and(dark, green_low, inside);
  // Fig. 7: a single dilate and erode.
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
  cv::dilate(inside, inside, k);
  cv::erode(inside, inside, k);
  out.inside_mask = inside;
  out.pixel_count = cv::countNonZero(inside);
  if (out.pixel_count == 0) return out;
  // Horizontal and vertical distributions (mouth pixels per column / row) and the mean.
  cv::Mat col_sum, row_sum;
  cv::reduce(inside / 255, col_sum, 0, cv::REDUCE_SUM, CV_32S);
  cv::reduce(inside / 255, row_sum, 1, cv::REDUCE_SUM, CV_32S);
  const std::vector<int> cols(col_sum.begin<int>(), col_sum.end<int>()), rows(row_sum.begin<int>(), row_sum.end<int>());
  const cv::Moments mo = cv::moments(inside, true);
  const double mx = mo.m10 / mo.m00, my = mo.m01 / mo.m00;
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
  std::vector<int> top(size_t(inside.cols), -1), bottom(size_t(inside.cols), -1);
  for (int y = 0; y < inside.rows; ++y) {
    const uchar* q = inside.ptr<uchar>(y);
    for (int x = 0; x < inside.cols; ++x)
      if (q[x]) {
        if (top[size_t(x)] < 0) top[size_t(x)] = y;
        bottom[size_t(x)] = y;
      }
  }
  cv::Mat outline = cv::Mat::zeros(inside.size(), CV_8UC1);
  for (int x = 0; x < inside.cols; ++x)
    if (top[size_t(x)] >= 0) {
      outline.at<uchar>(top[size_t(x)], x) = 255;
      outline.at<uchar>(bottom[size_t(x)], x) = 255;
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
