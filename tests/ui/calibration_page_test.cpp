// Screen 3, calibration: on the real cap12 footage through a file camera, thresholds and
// skin tolerance set by the operator, the profile saved and then used by faceover-track
// with the same thresholds; a camera that fails mid-way; refused profiles.
#include <QDoubleSpinBox>
#include <QProcess>
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "faceover/studio/calibration_page.h"
#include "faceover/studio/plots.h"
#include "faceover/studio/tracking_session.h"
#include "fake_gv_camera.h"
#include "studio_test_support.h"

using namespace faceover::studio;

namespace {

// Column `name` of row `row` (0 = first data row) of a CSV.
QString csv_cell(const QString& path, int row, const QString& name) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
  const QStringList header = lines.value(0).split(',');
  const int col = static_cast<int>(header.indexOf(name));
  return col < 0 ? QString() : lines.value(row + 1).split(',').value(col);
}

}  // namespace

class CalibrationPageTest : public QObject {
  Q_OBJECT
 private slots:
  void calibrateOnCap12ThenFaceoverTrackUsesTheSameThresholds();
  void cameraFailingMidCalibrationKeepsTheCalibration();
  void otherVersionOrDamagedProfilesAreRefused();
  void mouthThresholdWrittenByTheAppChangesTheTrackersAuState();
  void au26EditorFollowsTheTrackersLoweredCalibrationUnlessTyped();
};

void CalibrationPageTest::calibrateOnCap12ThenFaceoverTrackUsesTheSameThresholds() {
  TrackingSession session;
  CalibrationPage page(&session);
  page.resize(1400, 860);
  page.show();
  page.open_camera("file:" + studio_test::cap12(), /*pace=*/true);
  QTRY_VERIFY_WITH_TIMEOUT(page.last_report().calibrated && page.last_report().detectors[0].threshold > 0, 60000);
  QVERIFY(!page.last_report().left_template.isNull());
  // The operator nudges the left eye's template 2 px right: it is recut from the neutral
  // frame there, so the picture changes and the tracker keeps tracking with it.
  const QImage left_before = page.last_report().left_template;
  session.move_template(/*left_eye=*/true, QPointF(2, 0));
  QTRY_VERIFY_WITH_TIMEOUT(page.last_report().left_template != left_before, 20000);
  QCOMPARE(page.last_report().left_template.size(), left_before.size());
  const uint64_t after_move = session.frames();
  QTRY_VERIFY_WITH_TIMEOUT(session.frames() > after_move + 5 && page.last_report().found, 20000);
  // The operator's settings: AU2's threshold and constant, AU9's, the skin tolerance.
  page.apply_detector(0, 30.5, 4.25);
  page.apply_detector(2, 80.125, 9.5);
  page.apply_skin_tolerance(21.5);
  // AU12's row is the mouth corners' detector (the default source), in eye separations.
  QTRY_VERIFY_WITH_TIMEOUT(page.last_report().detectors[3].threshold > 0.3 && page.last_report().detectors[3].threshold < 1.5, 20000);
  page.apply_detector(3, 0.9375, 0.0625);
  QTRY_VERIFY_WITH_TIMEOUT(page.last_report().detectors[0].threshold == 30.5 && page.last_report().detectors[2].c == 9.5 &&
                               page.last_report().detectors[3].c == 0.0625 && page.last_report().skin_tolerance == 21.5,
                           20000);
  // The score plots scroll with the footage (six seconds of it for the screenshot).
  QTRY_VERIFY_WITH_TIMEOUT(page.au_plot(0)->samples(0) > 150, 60000);
  studio_test::screenshot(&page, "calibration");
  const QString dir = studio_test::scratch("calibration");
  const QString profile = dir + "/actor.json";
  QVERIFY2(page.save_profile(profile), qPrintable(page.last_message()));
  page.close_camera();
  const auto j = nlohmann::json::parse(studio_test::read_file(profile.toStdString()));
  QCOMPARE(j.at("skin").at("max_distance").get<double>(), 21.5);
  // faceover-track starts from the profile: its first frame's thresholds are the operator's.
  const QString csv = dir + "/track.csv";
  QProcess track;
  track.start(QString::fromStdString(studio_test::bin("faceover-track")),
              {"--input", studio_test::cap12(), "--profile", profile, "--csv", csv, "--max-frames", "3"});
  QVERIFY(track.waitForFinished(120000));
  QCOMPARE(track.exitCode(), 0);
  QCOMPARE(csv_cell(csv, 0, "found"), QString("1"));
  // The operator's constants are saved as set; the thresholds as they stand (they adapt
  // every 100 frames from the operator's starting values, as the paper's do).
  const auto& d = j.at("detectors");
  QCOMPARE(d.at(0).at("c").get<double>(), 4.25);
  QCOMPARE(d.at(2).at("c").get<double>(), 9.5);
  QVERIFY(std::abs(csv_cell(csv, 0, "au2_threshold").toDouble() - d.at(0).at("threshold").get<double>()) < 1e-4);
  QVERIFY(std::abs(csv_cell(csv, 0, "au9_threshold").toDouble() - d.at(2).at("threshold").get<double>()) < 1e-4);
  QVERIFY(std::abs(csv_cell(csv, 0, "au4_threshold").toDouble() - d.at(1).at("threshold").get<double>()) < 1e-4);
  const auto& lc = j.at("lip_corners");
  QCOMPARE(lc.at("au12_c").get<double>(), 0.0625);
  QVERIFY(std::abs(csv_cell(csv, 0, "au12_threshold").toDouble() - lc.at("au12_threshold").get<double>()) < 1e-4);
}

void CalibrationPageTest::cameraFailingMidCalibrationKeepsTheCalibration() {
  QVERIFY2(faceover::capture::testing::FakeGvCamera::installed(), "arv-fake-gv-camera-0.8 (aravis-tools) is not installed");
  const QString dir = studio_test::scratch("calibration_fault");
  TrackingSession session;
  CalibrationPage page(&session);
  // A calibration worth keeping, from the real footage.
  page.open_camera("file:" + studio_test::cap12(), false);
  QTRY_VERIFY_WITH_TIMEOUT(page.last_report().calibrated && page.last_report().detectors[0].threshold > 0, 60000);
  page.close_camera();
  QVERIFY(page.save_profile(dir + "/before.json"));
  // A GigE camera (Aravis' fake, over loopback) that is unplugged while it streams.
  faceover::capture::testing::FakeGvCamera camera("studio" + std::to_string(::getpid()));
  QVERIFY(camera.start());
  const QString spec = QString::fromStdString("gige:" + camera.device_id());
  page.open_camera(spec, false);
  const uint64_t seen = session.frames();
  QTRY_VERIFY_WITH_TIMEOUT(session.frames() > seen + 5, 30000);
  camera.kill_hard();
  QTRY_VERIFY_WITH_TIMEOUT(page.last_was_error(), 20000);
  QVERIFY2(page.last_message().contains(spec) && page.last_message().contains("lost"), qPrintable(page.last_message()));
  // Nothing learnt is lost: the calibration saves exactly as before.
  page.close_camera();
  QVERIFY2(page.save_profile(dir + "/after.json"), qPrintable(page.last_message()));
  auto detectors = [&](const QString& f) { return nlohmann::json::parse(studio_test::read_file(f.toStdString())).at("detectors"); };
  QCOMPARE(detectors(dir + "/after.json"), detectors(dir + "/before.json"));
  // The window is usable: the next camera opens and tracks.
  page.open_camera("file:" + studio_test::cap12(), false);
  const uint64_t before = session.frames();
  QTRY_VERIFY_WITH_TIMEOUT(session.frames() > before + 3 && !page.last_was_error(), 30000);
  page.close_camera();
}

void CalibrationPageTest::otherVersionOrDamagedProfilesAreRefused() {
  const QString dir = studio_test::scratch("calibration_refused");
  TrackingSession session;
  CalibrationPage page(&session);
  // Make a good profile first, from the real footage (lock-step, unpaced).
  page.open_camera("file:" + studio_test::cap12(), false);
  QTRY_VERIFY_WITH_TIMEOUT(page.last_report().calibrated, 60000);
  page.close_camera();
  QVERIFY(page.save_profile(dir + "/good.json"));
  QVERIFY(page.load_profile(dir + "/good.json"));
  auto j = nlohmann::json::parse(studio_test::read_file((dir + "/good.json").toStdString()));
  auto write = [&](const QString& name, const std::string& text) {
    std::ofstream(QString(dir + "/" + name).toStdString()) << text;
    return dir + "/" + name;
  };
  auto other = j;
  other["version"] = faceover::tracker::kProfileVersion + 1;  // a version this tracker does not read
  QVERIFY(!page.load_profile(write("v_next.json", other.dump())));
  QVERIFY2(page.last_message().contains("v_next.json") && page.last_message().contains("version"),
           qPrintable(page.last_message()));
  // A version-2 profile (before the mouth thresholds were stored) still loads.
  auto v2 = j;
  v2["version"] = 2;
  v2.erase("mouth_aus");
  QVERIFY2(page.load_profile(write("v2.json", v2.dump())), qPrintable(page.last_message()));
  QVERIFY(!page.load_profile(write("damaged.json", j.dump().substr(0, 40))));
  QVERIFY2(page.last_message().contains("damaged.json") && page.last_message().contains("not valid JSON"),
           qPrintable(page.last_message()));
  auto overrides = j;
  overrides["au_overrides"] = {{"version", 9}};
  QVERIFY(!page.load_profile(write("overrides_v9.json", overrides.dump())));
  QVERIFY2(page.last_message().contains("au_overrides.version 9"), qPrintable(page.last_message()));
  QVERIFY(page.last_was_error());
  // The good one still loads afterwards.
  QVERIFY(page.load_profile(dir + "/good.json"));
}

namespace {

struct Track {
  int found = 0, au20_on = 0, consistent = 0;
  double threshold_min = 1e9, threshold_max = -1e9;
};

// faceover-track over the first `frames` frames of cap12 from `profile`: how often AU20
// is on, the thresholds it used, and on how many rows the state is width >= threshold.
Track run_track(const QString& profile, const QString& csv, int frames) {
  QProcess track;
  track.start(QString::fromStdString(studio_test::bin("faceover-track")),
              {"--input", studio_test::cap12(), "--profile", profile, "--csv", csv, "--max-frames", QString::number(frames)});
  Track t;
  if (!track.waitForFinished(240000) || track.exitCode() != 0) return t;
  QFile f(csv);
  if (!f.open(QIODevice::ReadOnly)) return t;
  const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
  const QStringList header = lines.value(0).split(',');
  const auto col = [&](const char* n) { return static_cast<int>(header.indexOf(n)); };
  for (int i = 1; i < lines.size(); ++i) {
    const QStringList c = lines[i].split(',');
    if (c.value(col("found")) != "1") continue;
    ++t.found;
    const double width = c.value(col("mouth_width")).toDouble(), thr = c.value(col("au20_threshold")).toDouble();
    const bool on = c.value(col("au20")) == "1";
    t.au20_on += on;
    t.consistent += on == (width >= thr);
    t.threshold_min = std::min(t.threshold_min, thr);
    t.threshold_max = std::max(t.threshold_max, thr);
  }
  return t;
}

}  // namespace

// AU20's threshold set in the app is saved in the profile and is what the tracker (here
// faceover-track --profile) decides AU20 by: the state changes with it.
void CalibrationPageTest::mouthThresholdWrittenByTheAppChangesTheTrackersAuState() {
  const QString dir = studio_test::scratch("calibration_mouth");
  TrackingSession session;
  CalibrationPage page(&session);
  std::vector<double> widths;
  connect(&session, &TrackingSession::report, this, [&](const SessionReport& r) {
    // AU20's score is the mouth width (0 where no mouth opening was found).
    if (r.found && r.calibrated && r.aus[6].score > 0) widths.push_back(r.aus[6].score);
  });
  page.open_camera("file:" + studio_test::cap12(), /*pace=*/true);
  QTRY_VERIFY_WITH_TIMEOUT(page.last_report().calibrated && page.last_report().mouth_aus.valid(), 60000);
  QVERIFY(page.save_profile(dir + "/plain.json"));
  const double plain_threshold = page.last_report().mouth_aus.stretch_width;
  QTRY_VERIFY_WITH_TIMEOUT(widths.size() > 60, 60000);
  // The operator lowers AU20's threshold to the median width of the openings seen so far.
  std::vector<double> sorted = widths;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double threshold = std::round(sorted[sorted.size() / 2] * 1000) / 1000;
  QVERIFY2(threshold > 0 && threshold < plain_threshold, qPrintable(QString("median width %1, default %2").arg(threshold).arg(plain_threshold)));
  page.apply_mouth_threshold(20, threshold);
  QTRY_VERIFY2_WITH_TIMEOUT(page.last_report().mouth_aus.stretch_width == threshold &&
                                page.last_report().aus[6].threshold == threshold,
                            qPrintable(QString("status '%1', profile %2, tracker %3, wanted %4")
                                           .arg(page.last_report().status)
                                           .arg(page.last_report().mouth_aus.stretch_width)
                                           .arg(page.last_report().aus[6].threshold)
                                           .arg(threshold)),
                            20000);
  QVERIFY(page.save_profile(dir + "/edited.json"));
  page.close_camera();
  const auto j = nlohmann::json::parse(studio_test::read_file((dir + "/edited.json").toStdString()));
  QCOMPARE(j.at("version").get<int>(), faceover::tracker::kProfileVersion);
  QCOMPARE(j.at("mouth_aus").at("au20_stretch_width").get<double>(), threshold);

  const Track plain = run_track(dir + "/plain.json", dir + "/plain.csv", 300);
  const Track edited = run_track(dir + "/edited.json", dir + "/edited.csv", 300);
  qInfo("AU20 on: %d of %d frames with the default %.3f, %d of %d with the app's %.3f", plain.au20_on, plain.found,
        plain_threshold, edited.au20_on, edited.found, threshold);
  QVERIFY(plain.found > 200 && edited.found > 200);
  QCOMPARE(plain.threshold_min, plain_threshold);
  QCOMPARE(edited.threshold_min, threshold);
  QCOMPARE(edited.threshold_max, threshold);
  QCOMPARE(edited.consistent, edited.found);
  // About half the frames with an opening (a third or so of all) are at least its median
  // width: far more than at the default threshold.
  QVERIFY2(edited.au20_on > plain.au20_on + edited.found / 10,
           qPrintable(QString("AU20 on %1 (app) vs %2 (default)").arg(edited.au20_on).arg(plain.au20_on)));
}

// A neutral frame with the lips apart (cap12's frame 116, held for 2 s, then its frames
// 117–220, where the mouth closes by frame ~130): the tracker lowers its own AU26 thresholds
// (tracker.h MouthNeutral::Lowest) and the page's AU26 editor follows, so an Apply does not
// restore the open mouth's; a value the operator has typed there is left alone.
void CalibrationPageTest::au26EditorFollowsTheTrackersLoweredCalibrationUnlessTyped() {
  const QString clip = studio_test::scratch("calibration_open_neutral") + "/open_neutral.avi";
  {
    cv::VideoCapture in(studio_test::cap12().toStdString());
    QVERIFY(in.isOpened());
    cv::Mat frame;
    for (int f = 0; f <= 116; ++f) QVERIFY(in.read(frame));
    cv::VideoWriter out(clip.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, frame.size());
    QVERIFY(out.isOpened());
    for (int k = 0; k < 50; ++k) out.write(frame);
    for (int f = 117; f <= 220 && in.read(frame); ++f) out.write(frame);
  }
  for (const bool typed : {false, true}) {
    qInfo("operator typed in AU26's editor: %d", int(typed));
    TrackingSession session;
    CalibrationPage page(&session);
    page.open_camera("file:" + clip, /*pace=*/true);
    QTRY_VERIFY_WITH_TIMEOUT(page.last_report().calibrated && page.last_report().mouth.valid() &&
                                 page.mouth_threshold_editor(26)->value() > 0,
                             60000);
    const double first_open = page.last_report().mouth.open_height;
    QVERIFY2(first_open > 0.12, qPrintable(QString("the neutral frame's open threshold %1").arg(first_open)));
    QCOMPARE(page.mouth_threshold_editor(26)->value(), std::round(first_open * 1000) / 1000);
    if (typed) page.mouth_threshold_editor(26)->setValue(0.321);  // typed, not applied
    QTRY_VERIFY_WITH_TIMEOUT(page.last_report().mouth.open_height < first_open - 0.03, 60000);
    if (typed) {
      QCOMPARE(page.mouth_threshold_editor(26)->value(), 0.321);
    } else {
      const auto shows_the_trackers = [&] {
        return page.mouth_threshold_editor(26)->value() == std::round(page.last_report().mouth.open_height * 1000) / 1000;
      };
      QTRY_VERIFY_WITH_TIMEOUT(shows_the_trackers(), 5000);
      QVERIFY(page.mouth_threshold_editor(26)->value() < first_open - 0.03);
      page.resize(1400, 860);
      page.show();
      QTRY_VERIFY_WITH_TIMEOUT(page.au_plot(7)->samples(0) > 60, 60000);
      studio_test::screenshot(&page, "calibration_open_neutral");
    }
    page.close_camera();
  }
}

QTEST_MAIN(CalibrationPageTest)
#include "calibration_page_test.moc"
