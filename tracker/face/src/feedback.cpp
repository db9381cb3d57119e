// FaceTracker::draw_feedback: the paper's Fig. 8 real-time display.
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "faceover/tracker/tracker.h"

namespace faceover::tracker {

void FaceTracker::draw_feedback(cv::Mat& img, const Observation& obs) const {
  if (img.empty() || img.type() != CV_8UC3) return;
  const double scale = std::max(1.0, img.cols / 400.0);
  const int lw = std::max(1, int(scale));
  if (!obs.found) {
    cv::putText(img, obs.status == TrackStatus::Searching ? "searching" : "lost", {int(8 * scale), int(20 * scale)},
                cv::FONT_HERSHEY_SIMPLEX, 0.5 * scale, {0, 0, 255}, lw);
    return;
  }
  const cv::Scalar region_colour(255, 200, 0), eye_colour(0, 255, 0), side_colour(0, 255, 255);
  const FaceRegions& r = obs.regions;
  for (const cv::Rect& rect : {r.forehead, r.brow, r.nose, r.mouth, r.left_crows_feet, r.right_crows_feet})
    cv::rectangle(img, rect, region_colour, 1);
  const double es = obs.eye_separation_px;
  for (const cv::Point2d& e : {obs.left_eye_px, obs.right_eye_px})
    cv::circle(img, cv::Point(int(std::lround(e.x)), int(std::lround(e.y))), std::max(2, int(0.12 * es)), eye_colour, lw);
  cv::drawMarker(img, obs.bridge_of_nose_px, eye_colour, cv::MARKER_CROSS, std::max(4, int(0.15 * es)), lw);
  const int sy = int(std::lround(obs.head_sides.scan_y_px));
  for (double x : {obs.head_sides.left_x_px, obs.head_sides.right_x_px})
    cv::line(img, {int(std::lround(x)), sy - int(0.2 * es)}, {int(std::lround(x)), sy + int(0.2 * es)}, side_colour, lw);
  // Fig. 7's outline image over the mouth region, in red.
  if (!obs.mouth_outline.empty() && obs.mouth_outline.size() == r.mouth.size())
    img(r.mouth).setTo(cv::Scalar(0, 0, 255), obs.mouth_outline);
  // The mouth corners AU12 is read from (tracker.h Au12Source::LipCorners), in magenta.
  if (obs.lip_corners.found)
    for (const cv::Point2d& c : {obs.lip_corners.right_px, obs.lip_corners.left_px})
      cv::drawMarker(img, c, cv::Scalar(255, 0, 255), cv::MARKER_TILTED_CROSS, std::max(4, int(0.1 * es)), lw);
  // One icon per active AU, along the top.
  int x = int(8 * scale);
  for (std::size_t i = 0; i < kActionUnitCount; ++i) {
    if (!obs.aus[i].state) continue;
    const std::string label = "AU" + std::to_string(facs_number(i));
    const cv::Rect box(x, int(6 * scale), int(44 * scale), int(18 * scale));
    cv::rectangle(img, box, {0, 160, 255}, cv::FILLED);
    cv::putText(img, label, {box.x + int(3 * scale), box.y + int(13 * scale)}, cv::FONT_HERSHEY_SIMPLEX, 0.42 * scale,
                {0, 0, 0}, lw);
    x += box.width + int(4 * scale);
  }
  char pose[96];
  std::snprintf(pose, sizeof pose, "yaw %+.1f pitch %+.1f roll %+.1f", obs.yaw_rad * 57.29578, obs.pitch_rad * 57.29578,
                obs.roll_rad * 57.29578);
  cv::putText(img, pose, {int(8 * scale), img.rows - int(8 * scale)}, cv::FONT_HERSHEY_SIMPLEX, 0.45 * scale,
              {255, 255, 255}, lw);
}

}  // namespace faceover::tracker
