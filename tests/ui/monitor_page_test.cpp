// Screen 5, the live monitor: feedback feed, pose gauges, AU and FAP plots, dropped-frame,
// latency and timecode read-outs, and the avatar preview posed by the chain's FAPs.
#include <QPainter>
#include <QtTest>

#include <fstream>
#include <map>
#include <sstream>

#include "faceover/studio/avatar_preview.h"
#include "faceover/studio/calibration_page.h"
#include "faceover/studio/main_window.h"
#include "faceover/studio/monitor_page.h"
#include "faceover/studio/tracking_session.h"
#include "studio_test_support.h"

using namespace faceover::studio;

class MonitorPageTest : public QObject {
  Q_OBJECT
 private slots:
  void monitorFollowsTheCameraAndMovesTheAvatar();
  void previewMouthOpensOnHandMarkedOpenFrames();
};

void MonitorPageTest::monitorFollowsTheCameraAndMovesTheAvatar() {
  MainWindow w;
  w.resize(1400, 860);
  w.show();
  w.tabs()->setCurrentWidget(w.monitor());
  QVERIFY(!w.monitor()->load_avatar(studio_test::scratch("monitor_empty")));
  QVERIFY2(w.monitor()->last_message().contains("monitor_empty"), qPrintable(w.monitor()->last_message()));
  QVERIFY(w.monitor()->load_avatar(studio_test::generic_package()));
  w.calibration()->open_camera("file:" + studio_test::cap12(), /*pace=*/true);
  QTRY_VERIFY_WITH_TIMEOUT(w.monitor()->reports_seen() > 60, 60000);
  const QString text = w.monitor()->readout_text();
  QVERIFY2(text.contains("TC 10:00:0") && text.contains("dropped 0") && text.contains("chain 6 fr"), qPrintable(text));
  // The preview draws the chain's frames as they come (not only the neutral face).
  QTRY_VERIFY_WITH_TIMEOUT(w.monitor()->preview()->frames_rendered() > 3, 60000);
  QTRY_VERIFY_WITH_TIMEOUT(w.monitor()->preview()->rendered_sequence() > 0, 10000);
  studio_test::screenshot(&w, "monitor");
  w.tabs()->setCurrentWidget(w.calibration());
  studio_test::screenshot(&w, "window_calibration");
  w.calibration()->close_camera();
}

namespace {

// The hand marks (tests/data/tracker/cap12_truth.csv): frame -> mouth_open (1/0; -1 undecided).
std::map<uint64_t, int> hand_marked_mouths(uint64_t last_frame) {
  std::ifstream in(std::string(FACEOVER_SOURCE_DIR) + "/tests/data/tracker/cap12_truth.csv");
  std::map<uint64_t, int> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell[7];
    for (auto& c : cell) std::getline(ss, c, ',');
    const uint64_t frame = std::stoull(cell[0]);
    // Frame 0 is the neutral frame, before the chain's FIR has history.
    if (frame > 0 && frame <= last_frame && cell[5] != "-1") out[frame] = std::stoi(cell[5]);
  }
  return out;
}

// Share of the mouth box's pixels darker than the lips and skin: the open mouth's cavity.
double dark_share(const QImage& img, const QRectF& box) {
  const QRect r = box.toAlignedRect().intersected(img.rect());
  int dark = 0, all = 0;
  for (int y = r.top(); y <= r.bottom(); ++y)
    for (int x = r.left(); x <= r.right(); ++x) {
      ++all;
      if (qGray(img.pixel(x, y)) < 60) ++dark;
    }
  return all ? double(dark) / all : 0;
}

}  // namespace

// The preview's mouth opens on the frames a person marked open and stays shut on those
// marked closed: the camera's frames through the tracker, the chain, the deformer and
// the renderer, exactly the plugin's path. The reports are recorded as the file plays,
// then the marked ones are shown again one at a time (the live preview coalesces).
void MonitorPageTest::previewMouthOpensOnHandMarkedOpenFrames() {
  constexpr uint64_t kLast = 480;
  const auto marks = hand_marked_mouths(kLast);
  MainWindow w;
  w.resize(1400, 860);
  w.show();
  w.tabs()->setCurrentWidget(w.monitor());
  QVERIFY(w.monitor()->load_avatar(studio_test::generic_package()));
  std::map<uint64_t, SessionReport> by_source;
  connect(w.session(), &TrackingSession::report, this,
          [&](const SessionReport& r) { by_source[r.frame.source_sequence] = r; });
  // Paced at the file's 25 fps, as an operator watches it: the window takes every report.
  w.calibration()->open_camera("file:" + studio_test::cap12(), /*pace=*/true);
  QTRY_VERIFY_WITH_TIMEOUT(!by_source.empty() && by_source.rbegin()->first > kLast, 240000);
  w.calibration()->close_camera();

  struct Seen {
    double gap_px, dark;
    QImage image;
  };
  std::map<int, std::vector<Seen>> seen;  // by the hand mark
  for (const auto& [frame, open] : marks) {
    // The report whose chain output stands for the marked frame (±2 frames when a busy
    // GUI coalesced that one away).
    const SessionReport* r = nullptr;
    for (int d : {0, 1, -1, 2, -2})
      if (auto it = by_source.find(static_cast<uint64_t>(static_cast<int64_t>(frame) + d)); !r && it != by_source.end())
        r = &it->second;
    QVERIFY2(r, qPrintable(QString("no report near frame %1").arg(frame)));
    QVERIFY2(r->found, qPrintable(QString("frame %1 not tracked").arg(frame)));
    const int before = w.monitor()->preview()->frames_rendered();
    w.monitor()->show_report(*r);
    QTRY_VERIFY_WITH_TIMEOUT(w.monitor()->preview()->frames_rendered() > before &&
                                 w.monitor()->preview()->rendered_sequence() == r->frame.source_sequence,
                             20000);
    const AvatarPreview* p = w.monitor()->preview();
    seen[open].push_back({p->lip_gap_px(), dark_share(p->last_frame(), p->mouth_rect_px()), p->last_frame()});
    qInfo("frame %llu marked %s: FAP3 %.0f, lip gap %.1f px, dark %.3f, mouth box %.0f,%.0f %.0fx%.0f", static_cast<unsigned long long>(frame),
          open ? "open" : "closed", r->frame.fap[2], p->lip_gap_px(), seen[open].back().dark, p->mouth_rect_px().x(),
          p->mouth_rect_px().y(), p->mouth_rect_px().width(), p->mouth_rect_px().height());
  }
  QVERIFY(seen[1].size() >= 4 && seen[0].size() >= 4);
  auto mean = [](const std::vector<Seen>& v, double Seen::*f) {
    double s = 0;
    for (const auto& x : v) s += x.*f;
    return s / static_cast<double>(v.size());
  };
  const double open_gap = mean(seen[1], &Seen::gap_px), closed_gap = mean(seen[0], &Seen::gap_px);
  const double open_dark = mean(seen[1], &Seen::dark), closed_dark = mean(seen[0], &Seen::dark);
  qInfo("mean lip gap: open %.2f px, closed %.2f px; dark share: open %.3f, closed %.3f", open_gap, closed_gap,
        open_dark, closed_dark);
  // Side by side for the operator guide: the most open and the most closed.
  auto widest = std::max_element(seen[1].begin(), seen[1].end(), [](auto& a, auto& b) { return a.gap_px < b.gap_px; });
  auto shut = std::min_element(seen[0].begin(), seen[0].end(), [](auto& a, auto& b) { return a.gap_px < b.gap_px; });
  QImage pair(widest->image.width() * 2, widest->image.height(), QImage::Format_RGB888);
  QPainter painter(&pair);
  painter.drawImage(0, 0, shut->image);
  painter.drawImage(widest->image.width(), 0, widest->image);
  painter.end();
  QDir().mkpath(STUDIO_SHOTS);
  QVERIFY(pair.save(QString(STUDIO_SHOTS) + "/monitor_preview_closed_open.png"));
  // The preview is 320 px for a head of ~0.3 m: a dropped jaw opens the lips by pixels,
  // and the cavity between them shows dark.
  QVERIFY2(open_gap > closed_gap + 3.0, qPrintable(QString("lip gap open %1 closed %2").arg(open_gap).arg(closed_gap)));
  QVERIFY2(open_dark > 2 * closed_dark + 0.01,
           qPrintable(QString("dark share open %1 closed %2").arg(open_dark).arg(closed_dark)));
}

QTEST_MAIN(MonitorPageTest)
#include "monitor_page_test.moc"
