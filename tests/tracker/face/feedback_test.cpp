#include <gtest/gtest.h>

#include "faceover/tracker/tracker.h"

namespace faceover::tracker {
namespace {

Observation tracked_observation() {
  Observation o;
  o.found = true;
  o.status = TrackStatus::Tracked;
  o.left_eye_px = {260, 150};
  o.right_eye_px = {200, 150};
  o.eye_separation_px = 60;
  o.bridge_of_nose_px = {230, 150};
  o.head_sides.left_x_px = 150;
  o.head_sides.right_x_px = 310;
  o.head_sides.scan_y_px = 123;
  o.regions = make_regions(o.left_eye_px, o.right_eye_px, o.head_sides, {400, 300});
  o.mouth_outline = cv::Mat::zeros(o.regions.mouth.size(), CV_8UC1);
  o.mouth_outline.row(10).setTo(255);
  o.aus[0].state = 1;  // AU2 active → an icon
  return o;
}

TEST(Feedback, DrawsEyesRegionsMouthOutlineAndActiveAuIcons) {
  FaceTracker tracker;
  const cv::Mat blank(300, 400, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat img = blank.clone();
  const Observation o = tracked_observation();
  tracker.draw_feedback(img, o);
  EXPECT_GT(cv::norm(img, blank, cv::NORM_L1), 0.0);
  // The mouth outline row is drawn in red.
  const cv::Vec3b px = img.at<cv::Vec3b>(o.regions.mouth.y + 10, o.regions.mouth.x + 20);
  EXPECT_EQ(px, cv::Vec3b(0, 0, 255));
  // The AU icon box at the top-left.
  EXPECT_EQ(img.at<cv::Vec3b>(10, 12), cv::Vec3b(0, 160, 255));
  // No active AU → no icon there.
  cv::Mat img2 = blank.clone();
  Observation none = o;
  none.aus[0].state = 0;
  tracker.draw_feedback(img2, none);
  EXPECT_NE(img2.at<cv::Vec3b>(10, 12), cv::Vec3b(0, 160, 255));
}

TEST(Feedback, LostFramesAndOddImagesAreSafe) {
  FaceTracker tracker;
  cv::Mat img(300, 400, CV_8UC3, cv::Scalar(0, 0, 0));
  Observation lost;
  lost.status = TrackStatus::Lost;
  tracker.draw_feedback(img, lost);
  EXPECT_GT(cv::countNonZero(img.reshape(1)), 0);  // "lost" written
  cv::Mat grey(10, 10, CV_8UC1, cv::Scalar(0)), empty;
  tracker.draw_feedback(grey, tracked_observation());
  tracker.draw_feedback(empty, tracked_observation());
  EXPECT_EQ(cv::countNonZero(grey), 0);
  // A stale outline of the wrong size is ignored, not a crash.
  Observation odd = tracked_observation();
  odd.mouth_outline = cv::Mat::ones(3, 3, CV_8UC1);
  tracker.draw_feedback(img, odd);
}

}  // namespace
}  // namespace faceover::tracker
