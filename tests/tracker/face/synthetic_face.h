// A drawn face with known geometry for the tracker's unit tests: skin-coloured head
// ellipse on a grey background, eyes (white, dark iris), brows, nose, lips and an
// optional open mouth. Everything is placed from the parameters, so tests know exactly
// where the eyes, the head sides and the mouth are.
#pragma once

#include <cmath>

#include <opencv2/imgproc.hpp>

namespace faceover::tracker::testing {

struct DrawnFace {
  cv::Size size{400, 300};
  cv::Point2d head_centre{200, 150};
  cv::Size head_axes{75, 95};
  double eye_separation = 60;
  double feature_dx = 0;          ///< features shifted right of the head centre (yaw)
  double feature_dy = -15;        ///< eye line relative to the head centre
  double mouth_open_height = 0;   ///< px, 0 = closed
  double mouth_half_width_per_es = 0.38;  ///< the lips' half width: their corners at bridge ± this, 1 ES below it
  double roll_deg = 0;            ///< image rotated counter-clockwise about head_centre
  double gaze_dx = 0;             ///< both irises moved right inside the eye whites (px, unrotated)
  double brow_raise = 0;          ///< both brows moved up from their 0.28 ES above the eyes (px, unrotated)
  bool eyes_shut = false;         ///< squeezed shut: each eye a dark lid line on skin, no white, no iris
  cv::Scalar skin{120, 150, 205}, background{150, 160, 150};

  cv::Point2d bridge() const { return head_centre + cv::Point2d(feature_dx, feature_dy); }
  // Unrotated eye centres; subject's left eye is on the image right.
  cv::Point2d left_eye_unrotated() const { return bridge() + cv::Point2d(eye_separation / 2, 0); }
  cv::Point2d right_eye_unrotated() const { return bridge() - cv::Point2d(eye_separation / 2, 0); }
  cv::Point2d rotate(cv::Point2d p) const {
    const double th = roll_deg * M_PI / 180.0;
    const cv::Point2d d = p - head_centre;
    return head_centre + cv::Point2d(d.x * std::cos(th) + d.y * std::sin(th), -d.x * std::sin(th) + d.y * std::cos(th));
  }
  /// The lips' drawn half width (whole pixels, as cv::ellipse takes it) and their corners
  /// (subject's right = image left), 1 ES below the bridge.
  double mouth_half_width_px() const { return std::floor(mouth_half_width_per_es * eye_separation); }
  cv::Point2d right_lip_corner() const { return rotate(bridge() + cv::Point2d(-mouth_half_width_px(), eye_separation)); }
  cv::Point2d left_lip_corner() const { return rotate(bridge() + cv::Point2d(mouth_half_width_px(), eye_separation)); }
  cv::Point2d left_eye() const { return rotate(left_eye_unrotated()); }
  cv::Point2d right_eye() const { return rotate(right_eye_unrotated()); }

  cv::Mat draw() const {
    cv::Mat img(size, CV_8UC3, background);
    auto P = [](cv::Point2d p) { return cv::Point(int(std::lround(p.x)), int(std::lround(p.y))); };
    cv::ellipse(img, P(head_centre), head_axes, 0, 0, 360, skin, cv::FILLED, cv::LINE_AA);
    const double es = eye_separation;
    for (cv::Point2d e : {left_eye_unrotated(), right_eye_unrotated()}) {
      if (eyes_shut) {
        cv::ellipse(img, P(e), cv::Size(int(0.2 * es), int(0.03 * es)), 0, 0, 180, {60, 70, 95}, std::max(2, int(0.03 * es)),
                    cv::LINE_AA);
      } else {
        cv::ellipse(img, P(e), cv::Size(int(0.2 * es), int(0.09 * es)), 0, 0, 360, {235, 235, 235}, cv::FILLED, cv::LINE_AA);
        cv::circle(img, P(e + cv::Point2d(gaze_dx, 0)), int(0.08 * es), {40, 35, 30}, cv::FILLED, cv::LINE_AA);
      }
      cv::ellipse(img, P(e + cv::Point2d(0, -0.28 * es - brow_raise)), cv::Size(int(0.22 * es), int(0.05 * es)), 0, 180, 360,
                  {40, 50, 70}, std::max(2, int(0.04 * es)), cv::LINE_AA);
    }
    const cv::Point2d bn = bridge();
    cv::line(img, P(bn + cv::Point2d(0, 0.1 * es)), P(bn + cv::Point2d(-0.05 * es, 0.5 * es)), {95, 120, 170}, 2, cv::LINE_AA);
    const cv::Point2d mouth = bn + cv::Point2d(0, 1.0 * es);
    cv::ellipse(img, P(mouth), cv::Size(int(mouth_half_width_per_es * es), int(0.08 * es + mouth_open_height / 2)), 0, 0, 360,
                {95, 95, 175}, cv::FILLED, cv::LINE_AA);
    if (mouth_open_height > 0)
      cv::ellipse(img, P(mouth), cv::Size(int(0.3 * es), int(mouth_open_height / 2)), 0, 0, 360, {25, 20, 35},
                  cv::FILLED, cv::LINE_AA);
    if (roll_deg != 0) {
      const cv::Mat m = cv::getRotationMatrix2D(head_centre, roll_deg, 1.0);  // + = counter-clockwise on screen
      cv::Mat out;
      cv::warpAffine(img, out, m, size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, background);
      return out;
    }
    return img;
  }
};

}  // namespace faceover::tracker::testing
