// The studio's tracking session (ui/src/tracking_session.cpp) on the real cap12 footage
// through a file camera: the operator's template moves recut the templates at the irises
// the tracker's cold start cut them at, on the frame it cut them from (one cut,
// faceover::tracker::cut_actor_templates), not at the reported eye centres, which sit
// eye_opening_offset_per_es below the irises.
#include <QtTest>

#include <opencv2/core.hpp>

#include "faceover/studio/tracking_session.h"
#include "studio_test_support.h"

using namespace faceover::studio;

namespace {

// Mean absolute grey difference of two templates of the same size (−1 when they differ in size).
double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type() || a.empty()) return -1;
  return cv::norm(a, b, cv::NORM_L1) / double(a.total());
}

}  // namespace

class TrackingSessionTest : public QObject {
  Q_OBJECT
 private slots:
  void templateMovedAndMovedBackIsTheColdStartsTemplate();
};

void TrackingSessionTest::templateMovedAndMovedBackIsTheColdStartsTemplate() {
  TrackingSession session;
  session.open("file:" + studio_test::cap12(), /*pace=*/true);
  QTRY_VERIFY_WITH_TIMEOUT(session.profile() && session.profile()->templates.valid(), 60000);
  const faceover::tracker::EyeTemplates original = session.profile()->templates;
  const cv::Mat left0 = original.left.clone(), right0 = original.right.clone();

  // A move of nothing recuts exactly the cold start's templates.
  session.move_template(/*left_eye=*/true, QPointF(0, 0));
  session.move_template(/*left_eye=*/false, QPointF(0, 0));
  uint64_t seen = session.frames();
  QTRY_VERIFY_WITH_TIMEOUT(session.frames() > seen + 5, 20000);
  auto p = session.profile();
  QVERIFY(p && p->templates.valid());
  QCOMPARE(cv::norm(p->templates.left, left0, cv::NORM_INF), 0.0);
  QCOMPARE(cv::norm(p->templates.right, right0, cv::NORM_INF), 0.0);

  // 2 px right changes the left template (the right one is recut where it was, at the
  // scale of the new eye separation).
  session.move_template(true, QPointF(2, 0));
  QTRY_VERIFY_WITH_TIMEOUT(mean_abs_diff(session.profile()->templates.left, left0) > 1.0, 20000);
  // Let the restarted tracker re-find the face (its first frame runs the cascades): the
  // templates are still recut on the cold start's frame, so moving back restores them.
  seen = session.frames();
  QTRY_VERIFY_WITH_TIMEOUT(session.frames() > seen + 10, 20000);
  session.move_template(true, QPointF(-2, 0));
  QTRY_VERIFY_WITH_TIMEOUT(mean_abs_diff(session.profile()->templates.left, left0) < 0.05, 20000);
  p = session.profile();
  QVERIFY(cv::norm(p->templates.left, left0, cv::NORM_INF) <= 1.0);  // x + 2 − 2 may differ in the last bit
  QCOMPARE(cv::norm(p->templates.right, right0, cv::NORM_INF), 0.0);
  session.close();
}

QTEST_MAIN(TrackingSessionTest)
#include "tracking_session_test.moc"
