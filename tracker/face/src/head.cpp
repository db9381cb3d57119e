#include "faceover/tracker/head.h"

#include <algorithm>
#include <cmath>

namespace faceover::tracker {
namespace {

cv::Rect clip(cv::Rect r, cv::Size s) { return r & cv::Rect(0, 0, s.width, s.height); }

cv::Rect rect_from(double x0, double y0, double x1, double y1) {
  const int ix0 = int(std::lround(std::min(x0, x1))), iy0 = int(std::lround(std::min(y0, y1)));
  const int ix1 = int(std::lround(std::max(x0, x1))), iy1 = int(std::lround(std::max(y0, y1)));
  return {ix0, iy0, std::max(0, ix1 - ix0), std::max(0, iy1 - iy0)};
}

}  // namespace

HeadSides find_head_sides(const cv::Mat& bgr, const SkinModel& skin, cv::Point2d bridge_px, double es,
                          const HeadSideScan& scan) {
  HeadSides out;
  out.left_x_px = out.right_x_px = bridge_px.x;
  if (bgr.empty() || bgr.type() != CV_8UC3 || !(es > 0)) return out;
  const int y = int(std::lround(bridge_px.y - scan.forehead_offset_per_es * es));
  out.scan_y_px = y;
  if (y < 0 || y >= bgr.rows) return out;
  const int x0 = std::clamp(int(std::lround(bridge_px.x)), 0, bgr.cols - 1);
  const int reach = int(std::lround(scan.max_half_width_per_es * es));
  // One row of the skin mask across the scan, the whole reach both ways.
  const cv::Rect row = clip(cv::Rect(x0 - reach, y, 2 * reach + 1, 1), bgr.size());
  const cv::Mat m = skin.mask(bgr, row);
  auto walk = [&](int dir) {
    int last_skin = x0, gap = 0;
    for (int x = x0 + dir; std::abs(x - x0) <= reach && x >= row.x && x < row.x + row.width; x += dir) {
      if (m.at<uchar>(0, x - row.x)) {
        last_skin = x;
        gap = 0;
      } else if (++gap > scan.max_gap_px) {
        break;
      }
    }
    return last_skin;
  };
  out.left_x_px = walk(-1);
  out.right_x_px = walk(+1);
  return out;
}

FaceRegions make_regions(cv::Point2d left_eye, cv::Point2d right_eye, const HeadSides& sides, cv::Size frame) {
  FaceRegions r;
  const double es = cv::norm(left_eye - right_eye);
  if (!(es > 0)) return r;
  const cv::Point2d bn = 0.5 * (left_eye + right_eye);
  r.forehead = clip(rect_from(right_eye.x - 0.2 * es, bn.y - 1.05 * es, left_eye.x + 0.2 * es, bn.y - 0.5 * es), frame);
  r.brow = clip(rect_from(bn.x - 0.25 * es, bn.y - 0.5 * es, bn.x + 0.25 * es, bn.y - 0.05 * es), frame);
  r.nose = clip(rect_from(bn.x - 0.3 * es, bn.y + 0.1 * es, bn.x + 0.3 * es, bn.y + 0.55 * es), frame);
  r.mouth = clip(rect_from(bn.x - 0.75 * es, bn.y + 0.75 * es, bn.x + 0.75 * es, bn.y + 1.6 * es), frame);
  // Crow's-feet outside each eye, not beyond the head side when one was found.
  const bool have_sides = sides.width_px() > 0;
  double rx0 = right_eye.x - 0.75 * es, lx1 = left_eye.x + 0.75 * es;
  if (have_sides) {
    rx0 = std::max(rx0, sides.left_x_px);
    lx1 = std::min(lx1, sides.right_x_px);
  }
  r.right_crows_feet = clip(rect_from(rx0, right_eye.y - 0.2 * es, right_eye.x - 0.3 * es, right_eye.y + 0.35 * es), frame);
  r.left_crows_feet = clip(rect_from(left_eye.x + 0.3 * es, left_eye.y - 0.2 * es, lx1, left_eye.y + 0.35 * es), frame);
  return r;
}

}  // namespace faceover::tracker
