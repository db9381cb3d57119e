// Screen 4, per-AU overrides: a mute of AU26 set in the app and saved into the actor
// profile silences open_jaw (FAP 3) in the real plugin's face records, from the next
// tick after the profile parameter changes; the FIR delay shown beside each setting.
#include <dlfcn.h>
#include <vsp/vsp_plugin.h>

#include <QtTest>

#include <nlohmann/json.hpp>

#include "faceover/studio/calibration_page.h"
#include "faceover/studio/main_window.h"
#include "faceover/studio/overrides_page.h"
#include "faceover/studio/tracking_session.h"
#include "studio_test_support.h"

using namespace faceover::studio;

namespace {

void log_cb(VspHostContext, uint32_t, const char*) {}

// The real faceover.so, driven as a host would, lock-step on a file camera.
struct Plugin {
  void* handle = nullptr;
  const VspPluginApi* api = nullptr;
  VspInstance inst = nullptr;
  VspHostApi host{sizeof(VspHostApi), VSP_ABI_VERSION, nullptr, "studio_test", "faceover://default", "lin_rec709", log_cb};
  std::vector<float> pixels = std::vector<float>(160 * 90 * 4);
  uint64_t n = 0;

  Plugin() {
    handle = dlopen(FACEOVER_PLUGIN_PATH, RTLD_NOW | RTLD_LOCAL);
    if (!handle) return;
    auto get = reinterpret_cast<VspGetApiFn>(dlsym(handle, VSP_ENTRY_SYMBOL));
    if (!get || get(VSP_ABI_VERSION, &host, &api) != VSP_OK) return;
    const VspInstanceDesc desc{sizeof desc, 160, 90, 25, 1, 0, VSP_PIX_RGBA32F, 1, 1};
    api->create(&desc, &inst);
  }
  ~Plugin() {
    if (api) {
      api->destroy(inst);
      api->unload();
    }
    if (handle) dlclose(handle);
  }
  int32_t set(const char* name, const std::string& value) {
    for (uint32_t i = 0; i < api->param_count; ++i)
      if (std::string(name) == api->params[i].name) {
        const VspParamValue v{sizeof(VspParamValue), VSP_PARAM_STRING, 0, 0, value.c_str()};
        return api->set_param(inst, i, &v);
      }
    return -1;
  }
  VspFaceFrame tick() {
    VspLayer layer{sizeof layer, VSP_PIX_RGBA32F, 160, 90, pixels.data(), 160 * 16, "lin_rec709", 0, 0, 160, 90};
    VspFaceFrame face{};
    face.struct_size = sizeof face;
    const VspTick t{sizeof(VspTick), 0, n, 0,
                    VspTimecode{1, 0, static_cast<uint8_t>(n / 25 % 60), static_cast<uint8_t>(n % 25), 0, {0, 0, 0}, 25, 1}};
    ++n;
    api->process(inst, &t, nullptr, &layer, &face);
    return face;
  }
};

}  // namespace

class OverridesPageTest : public QObject {
  Q_OBJECT
 private slots:
  void muteAu26WrittenByTheAppSilencesOpenJawInThePlugin();
  void firDelayShownBesideTheSetting();
  void profileAndOverridesAreOneWriteAFailedOverrideStepKeepsTheOldFile();
};

void OverridesPageTest::muteAu26WrittenByTheAppSilencesOpenJawInThePlugin() {
  MainWindow w;
  // Calibrate on cap12 (lock-step, unpaced), as the operator would on the live camera.
  w.calibration()->open_camera("file:" + studio_test::cap12(), false);
  QTRY_VERIFY_WITH_TIMEOUT(w.calibration()->last_report().calibrated, 60000);
  w.calibration()->close_camera();
  const QString dir = studio_test::scratch("overrides");
  QVERIFY(w.calibration()->save_profile(dir + "/plain.json"));
  w.overrides()->set_muted(26, true);
  // A smile curve as an operator might set it (shown in the screenshot; AU12 does not
  // move open_jaw).
  auto o = w.overrides()->overrides();
  o.for_au(12).gain = 1.4;
  o.for_au(12).offset = -0.1;
  o.for_au(12).gamma = 1.6;
  w.overrides()->set_overrides(o);
  QVERIFY(w.session()->overrides().for_au(26).mute);
  QVERIFY(w.calibration()->save_profile(dir + "/muted.json"));
  w.overrides()->resize(1100, 520);
  w.overrides()->show();
  studio_test::screenshot(w.overrides(), "overrides");
  const auto j = nlohmann::json::parse(studio_test::read_file((dir + "/muted.json").toStdString()));
  QCOMPARE(j.at("au_overrides").at("aus").at("26").at("mute").get<bool>(), true);
  QCOMPARE(j.at("format").get<std::string>(), std::string("faceover.actor_profile"));

  Plugin plugin;
  QVERIFY(plugin.api && plugin.inst);
  QCOMPARE(plugin.set("camera", "file:" + studio_test::cap12().toStdString()), VSP_OK);
  QCOMPARE(plugin.set("camera_sync", "lockstep"), VSP_OK);
  QCOMPARE(plugin.set("profile", (dir + "/plain.json").toStdString()), VSP_OK);
  // cap12 opens its mouth around frames 110–140: open_jaw moves with the plain profile.
  float open_plain = 0;
  for (int i = 0; i < 170; ++i) {
    const VspFaceFrame f = plugin.tick();
    open_plain = std::max(open_plain, f.values[2]);
  }
  QVERIFY2(open_plain > 50, qPrintable(QString("open_jaw peaked at %1 with no override").arg(open_plain)));
  // The app's mute: from the very next tick, open_jaw stays at rest over the same footage.
  QCOMPARE(plugin.set("profile", (dir + "/muted.json").toStdString()), VSP_OK);
  int tracked = 0;
  for (int i = 0; i < 170; ++i) {
    const VspFaceFrame f = plugin.tick();
    QCOMPARE(f.values[2], 0.0f);
    QVERIFY(f.fap_mask[0] & (uint64_t{1} << 2));  // still sent: "at rest", not "no value"
    tracked += f.tracked;
  }
  QVERIFY(tracked > 100);
  // A damaged override block is refused by set_param; the muted profile stays in force.
  std::ofstream((dir + "/bad.json").toStdString()) << R"({"au_overrides": {"version": 1, "aus": {"26": {"gain": -3}}}})";
  QVERIFY(plugin.set("profile", (dir + "/bad.json").toStdString()) != VSP_OK);
}

void OverridesPageTest::firDelayShownBesideTheSetting() {
  TrackingSession session;
  OverridesPage page(&session);
  faceover::anim::AuOverrides o;
  o.for_au(2).rise_s = 0.4;  // wants ceil(2.5 σ) = 10 frames at 25 fps; the cap is 6
  page.set_overrides(o);
  const int natural = faceover::anim::natural_half_length(0.4, 25.0);
  QCOMPARE(page.delay_text(0), QString("6 frames (wants %1)").arg(natural));
  o.max_latency_frames = 13;
  page.set_overrides(o);
  QCOMPARE(page.delay_text(0), QString("%1 frames").arg(natural));
  QCOMPARE(page.overrides(), o);
  QCOMPARE(session.overrides(), o);
  // Saved into a profile that is not JSON: refused, the file untouched.
  const QString dir = studio_test::scratch("overrides_fir");
  std::ofstream((dir + "/broken.json").toStdString()) << "{ not json";
  QVERIFY(!page.save_to_profile(dir + "/broken.json"));
  QVERIFY2(page.last_message().contains("broken.json"), qPrintable(page.last_message()));
  QCOMPARE(studio_test::read_file((dir + "/broken.json").toStdString()), std::string("{ not json"));
}

// The profile and its overrides are one atomic write: when the overrides step fails
// (overrides that would not load), nothing is written, and the file on disk stays the
// old profile with the old overrides, byte for byte, still loading.
void OverridesPageTest::profileAndOverridesAreOneWriteAFailedOverrideStepKeepsTheOldFile() {
  MainWindow w;
  w.calibration()->open_camera("file:" + studio_test::cap12(), false);
  QTRY_VERIFY_WITH_TIMEOUT(w.calibration()->last_report().calibrated, 60000);
  w.calibration()->close_camera();
  const QString dir = studio_test::scratch("overrides_one_write");
  const QString path = dir + "/actor.json";
  w.overrides()->set_muted(26, true);
  QVERIFY(w.calibration()->save_profile(path));
  const std::string saved = studio_test::read_file(path.toStdString());
  const auto j = nlohmann::json::parse(saved);
  QVERIFY(j.contains("templates") && j.contains("au_overrides"));
  QVERIFY(j.at("au_overrides").at("aus").at("26").at("mute").get<bool>());

  // The next save's overrides step fails: a gain the loader refuses.
  auto bad = w.session()->overrides();
  bad.for_au(26).mute = false;
  bad.for_au(4).gain = -2;
  w.session()->set_overrides(bad);
  QVERIFY(!w.calibration()->save_profile(path));
  QVERIFY2(w.calibration()->last_message().contains("actor.json") && w.calibration()->last_message().contains("gain"),
           qPrintable(w.calibration()->last_message()));
  QCOMPARE(studio_test::read_file(path.toStdString()), saved);
  QVERIFY(faceover::anim::load_au_overrides(path.toStdString()).for_au(26).mute);
  (void)faceover::tracker::ActorProfile::load(path.toStdString());
  // No temporary left beside it either.
  QCOMPARE(QDir(dir).entryList(QDir::Files | QDir::Hidden).filter(".tmp").size(), 0);
}

QTEST_MAIN(OverridesPageTest)
#include "overrides_page_test.moc"
