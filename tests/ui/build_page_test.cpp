// Screen 2, the avatar build: progress to 100 % on a worker thread, a rotatable render,
// the package saved; cancel; a mark-up with a missing point refused.
#include <QtTest>

#include <nlohmann/json.hpp>

#include "faceover/model/package.h"
#include "faceover/studio/avatar_preview.h"
#include "faceover/studio/build_page.h"
#include "studio_test_support.h"

using namespace faceover::studio;

class BuildPageTest : public QObject {
  Q_OBJECT
 private slots:
  void buildReaches100AndSavesAPackage();
  void cancelStopsTheBuildAndWritesNothing();
  void markupWithAMissingPointIsRefused();
  void cancelInsideTheTextureStageReturnsWithinAFractionOfIt();
};

void BuildPageTest::buildReaches100AndSavesAPackage() {
  BuildPage page;
  page.resize(1200, 700);
  page.show();
  page.set_markup_file(studio_test::photos_dir() + "/markup.json");
  QSignalSpy finished(&page, &BuildPage::build_finished);
  QVERIFY(page.start_build());
  QVERIFY(page.building());
  // The window keeps running while the build goes on: events are processed here.
  QTRY_VERIFY_WITH_TIMEOUT(!page.building(), 280000);
  QCOMPARE(finished.count(), 1);
  QCOMPARE(finished.at(0).at(0).toBool(), true);
  QVERIFY2(page.has_result(), qPrintable(page.last_message()));
  QCOMPARE(page.progress_percent(), 100);
  QTRY_VERIFY_WITH_TIMEOUT(page.preview()->frames_rendered() >= 1, 60000);
  const QImage front = page.preview()->last_frame();
  // Turn the head: a new frame, different from the front view.
  page.preview()->set_pose(1.2, 0.1);
  QTRY_VERIFY_WITH_TIMEOUT(page.preview()->frames_rendered() >= 2, 60000);
  QVERIFY(page.preview()->last_frame() != front);
  page.preview()->set_pose(0.5, 0.05);
  QTRY_VERIFY_WITH_TIMEOUT(page.preview()->frames_rendered() >= 3, 60000);
  studio_test::screenshot(&page, "build");
  const QString out = studio_test::scratch("build_out") + "/actor_avatar";
  QVERIFY2(page.save_package(out), qPrintable(page.last_message()));
  const auto pkg = faceover::model::load_package(out.toStdString());
  QVERIFY(!pkg.head.parts.empty());
  QCOMPARE(QString::fromStdString(pkg.info.name), QString("avatar"));
}

void BuildPageTest::cancelStopsTheBuildAndWritesNothing() {
  BuildPage page;
  page.set_markup_file(studio_test::photos_dir() + "/markup.json");
  QSignalSpy finished(&page, &BuildPage::build_finished);
  QVERIFY(page.start_build());
  page.cancel_build();
  QTRY_VERIFY_WITH_TIMEOUT(!page.building(), 120000);
  QCOMPARE(finished.count(), 1);
  QCOMPARE(finished.at(0).at(0).toBool(), false);
  QVERIFY(!page.has_result());
  QVERIFY2(page.last_message().contains("cancelled"), qPrintable(page.last_message()));
  QCOMPARE(page.progress_percent(), 0);
  QVERIFY(!page.save_package(studio_test::scratch("build_cancelled") + "/x"));
  // Usable afterwards: another build can start (and is cancelled again to keep CI short).
  QVERIFY(page.start_build());
  page.cancel_build();
  QTRY_VERIFY_WITH_TIMEOUT(!page.building(), 120000);
}

void BuildPageTest::markupWithAMissingPointIsRefused() {
  const QString dir = studio_test::scratch("build_missing");
  auto j = nlohmann::json::parse(studio_test::read_file((studio_test::photos_dir() + "/markup.json").toStdString()));
  j["side"]["points"].erase("10.4");
  QFile f(dir + "/markup.json");
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write(QByteArray::fromStdString(j.dump()));
  f.close();
  BuildPage page;
  page.set_markup_file(dir + "/markup.json");
  QVERIFY(!page.start_build());
  QVERIFY(!page.building());
  QVERIFY(page.last_was_error());
  QVERIFY2(page.last_message().contains("10.4") && page.last_message().contains(dir + "/markup.json"),
           qPrintable(page.last_message()));
}

// Cancel is polled inside the long stages: pressed as the pelted texture starts, the
// build stops in a small part of the time that stage takes uncancelled, both measured
// here on the same machine (no absolute timing).
void BuildPageTest::cancelInsideTheTextureStageReturnsWithinAFractionOfIt() {
  BuildPage page;
  page.set_markup_file(studio_test::photos_dir() + "/markup.json");
  QElapsedTimer clock;
  qint64 conformed_ms = -1, textured_ms = -1, cancelled_at_ms = -1, done_ms = -1;
  bool cancel_at_texture = false;
  connect(&page, &BuildPage::progress_line, this, [&](const QString& line) {
    if (line.startsWith("conformed:")) {
      conformed_ms = clock.elapsed();
      if (cancel_at_texture) {
        page.cancel_build();
        cancelled_at_ms = clock.elapsed();
      }
    }
    if (line.startsWith("texture:")) textured_ms = clock.elapsed();
  });
  connect(&page, &BuildPage::build_finished, this, [&](bool) { done_ms = clock.elapsed(); });

  // Uncancelled: how long the build and its texture stage take here, now.
  clock.start();
  QVERIFY(page.start_build());
  QTRY_VERIFY_WITH_TIMEOUT(!page.building(), 280000);
  QVERIFY2(page.has_result(), qPrintable(page.last_message()));
  QVERIFY(conformed_ms > 0 && textured_ms > conformed_ms && done_ms >= textured_ms);
  const double full_ms = static_cast<double>(done_ms), texture_ms = static_cast<double>(textured_ms - conformed_ms);

  // Cancelled as the texture stage starts.
  cancel_at_texture = true;
  conformed_ms = textured_ms = done_ms = -1;
  clock.restart();
  QVERIFY(page.start_build());
  QTRY_VERIFY_WITH_TIMEOUT(!page.building(), 280000);
  QVERIFY(cancelled_at_ms >= 0 && done_ms >= cancelled_at_ms);
  QVERIFY2(page.last_message().contains("cancelled"), qPrintable(page.last_message()));
  QVERIFY(!page.has_result());
  QCOMPARE(textured_ms, qint64(-1));  // the texture stage never finished
  const double cancel_ms = static_cast<double>(done_ms - cancelled_at_ms);
  qInfo("uncancelled build %.0f ms, its texture stage %.0f ms; cancel at the texture's start returned in %.0f ms", full_ms,
        texture_ms, cancel_ms);
  QVERIFY2(cancel_ms < 0.5 * texture_ms,
           qPrintable(QString("cancel took %1 ms, the texture stage %2 ms").arg(cancel_ms).arg(texture_ms)));
}

QTEST_MAIN(BuildPageTest)
#include "build_page_test.moc"
