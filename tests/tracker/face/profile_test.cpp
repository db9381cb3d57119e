#include "faceover/tracker/profile.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "faceover/support/error.h"
#include "faceover/tracker/tracker.h"

namespace faceover::tracker {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("faceover_tracker_profile_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

ActorProfile sample_profile() {
  ActorProfile p;
  p.templates.left = cv::Mat(17, 25, CV_8UC1);
  p.templates.right = cv::Mat(17, 25, CV_8UC1);
  cv::randu(p.templates.left, 0, 255);
  cv::randu(p.templates.right, 0, 255);
  p.templates.eye_separation_px = 40;
  p.neutral = {140, 111, {230.5, 150.25}, 60};
  p.neutral.delta = 0.0375;
  p.skin = SkinModel({150, 100, 160}, 22.5, 0.25);
  p.has_detectors = true;
  for (std::size_t i = 0; i < kWrinkleDetectorCount; ++i) p.detectors[i] = {10.0 + double(i), 2.5};
  return p;
}

// The file name the saved JSON at `json_path` gives its `side` ("left"/"right") template.
std::string template_name(const fs::path& json_path, const std::string& side) {
  std::ifstream in(json_path);
  return nlohmann::json::parse(in).at("templates").at(side).get<std::string>();
}

// Copies the saved profile's templates to the fixed names older trackers wrote
// (<stem>.left_eye.png, <stem>.right_eye.png), which the hand-written JSONs below name.
void keep_fixed_names(const fs::path& json_path) {
  const fs::path dir = json_path.parent_path();
  const std::string stem = json_path.stem().string();
  fs::copy_file(dir / template_name(json_path, "left"), dir / (stem + ".left_eye.png"), fs::copy_options::overwrite_existing);
  fs::copy_file(dir / template_name(json_path, "right"), dir / (stem + ".right_eye.png"), fs::copy_options::overwrite_existing);
}

TEST(ActorProfile, SaveThenLoadRoundTrips) {
  const fs::path dir = temp_dir("roundtrip");
  const ActorProfile p = sample_profile();
  p.save(dir / "actor.json");
  EXPECT_TRUE(fs::exists(dir / template_name(dir / "actor.json", "left")));
  EXPECT_TRUE(fs::exists(dir / template_name(dir / "actor.json", "right")));
  const ActorProfile q = ActorProfile::load(dir / "actor.json");
  EXPECT_EQ(cv::norm(p.templates.left, q.templates.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(p.templates.right, q.templates.right, cv::NORM_INF), 0.0);
  EXPECT_DOUBLE_EQ(q.templates.eye_separation_px, 40);
  EXPECT_DOUBLE_EQ(q.neutral.head_width_px, 140);
  EXPECT_DOUBLE_EQ(q.neutral.head_depth_px, 111);
  EXPECT_DOUBLE_EQ(q.neutral.bridge_of_nose_px.y, 150.25);
  EXPECT_DOUBLE_EQ(q.neutral.eye_separation_px, 60);
  EXPECT_DOUBLE_EQ(q.neutral.delta, 0.0375);  // δ₀, the cylinder yaw's neutral (pose.h)
  ASSERT_TRUE(q.skin.ready());
  EXPECT_DOUBLE_EQ(q.skin.mean_ycbcr()[2], 160);
  EXPECT_DOUBLE_EQ(q.skin.max_distance(), 22.5);
  ASSERT_TRUE(q.has_detectors);
  EXPECT_DOUBLE_EQ(q.detectors[3].threshold, 13.0);
  EXPECT_DOUBLE_EQ(q.detectors[4].c, 2.5);
  fs::remove_all(dir);
}

void write(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

std::string error_of(const fs::path& p) {
  try {
    ActorProfile::load(p);
  } catch (const faceover::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ActorProfile, ErrorsNameTheFileAndTheField) {
  const fs::path dir = temp_dir("errors");
  EXPECT_NE(error_of(dir / "missing.json").find("missing.json"), std::string::npos);
  write(dir / "bad.json", "{ not json");
  EXPECT_NE(error_of(dir / "bad.json").find("not valid JSON"), std::string::npos);
  write(dir / "fmt.json", R"({"format": "something", "version": 1})");
  EXPECT_NE(error_of(dir / "fmt.json").find("format"), std::string::npos);
  sample_profile().save(dir / "ok.json");
  keep_fixed_names(dir / "ok.json");
  write(dir / "no_es.json",
        R"({"format": "faceover.actor_profile", "version": 2, "templates": {"left": "ok.left_eye.png", "right": "ok.right_eye.png"}})");
  EXPECT_NE(error_of(dir / "no_es.json").find("templates.eye_separation_px"), std::string::npos);
  write(dir / "no_png.json",
        R"({"format": "faceover.actor_profile", "version": 2, "templates": {"left": "gone.png", "right": "ok.right_eye.png", "eye_separation_px": 40}})");
  EXPECT_NE(error_of(dir / "no_png.json").find("gone.png"), std::string::npos);
  write(dir / "bad_type.json",
        R"({"format": "faceover.actor_profile", "version": 2, "templates": {"left": "ok.left_eye.png", "right": "ok.right_eye.png", "eye_separation_px": "forty"}})");
  EXPECT_NE(error_of(dir / "bad_type.json").find("wrong type"), std::string::npos);
  fs::remove_all(dir);
}

// parse() is load() without the disk: the same JSON and PNG bytes served from memory give
// the same profile, the PNGs are asked for at the folder of the path given, and a PNG the
// reader cannot give is the same error that names it.
TEST(ActorProfile, ParseFromMemoryMatchesLoadAndAsksTheReaderForThePngs) {
  const fs::path dir = temp_dir("parse");
  const ActorProfile p = sample_profile();
  p.save(dir / "actor.json");
  auto slurp = [](const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  std::map<fs::path, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files["/in/memory" / e.path().filename()] = slurp(e.path());
  fs::remove_all(dir);  // nothing on disk from here on
  std::vector<fs::path> asked;
  const auto reader = [&](const fs::path& f) -> std::optional<std::string> {
    asked.push_back(f);
    const auto it = files.find(f);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
  const ActorProfile q = ActorProfile::parse(files.at("/in/memory/actor.json"), "/in/memory/actor.json", reader);
  EXPECT_EQ(cv::norm(p.templates.left, q.templates.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(p.templates.right, q.templates.right, cv::NORM_INF), 0.0);
  EXPECT_DOUBLE_EQ(q.neutral.bridge_of_nose_px.y, 150.25);
  ASSERT_EQ(asked.size(), 2u);
  EXPECT_EQ(asked[0].parent_path(), fs::path("/in/memory"));
  files.erase(asked[0]);
  try {
    (void)ActorProfile::parse(files.at("/in/memory/actor.json"), "/in/memory/actor.json", reader);
    ADD_FAILURE() << "a PNG the reader cannot give must be refused";
  } catch (const faceover::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read eye template " + asked[0].string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/in/memory/actor.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)ActorProfile::parse("{ not json", "x.json", reader), faceover::Error);
}

TEST(ActorProfile, OtherVersionsAreRefusedWithTheReason) {
  const fs::path dir = temp_dir("versions");
  sample_profile().save(dir / "ok.json");
  keep_fixed_names(dir / "ok.json");
  const std::string templates = R"("templates": {"left": "ok.left_eye.png", "right": "ok.right_eye.png", "eye_separation_px": 40})";
  write(dir / "v1.json", R"({"format": "faceover.actor_profile", "version": 1, )" + templates + "}");
  EXPECT_NE(error_of(dir / "v1.json").find("version 1 was written by an older tracker"), std::string::npos)
      << error_of(dir / "v1.json");
  write(dir / "v9.json", R"({"format": "faceover.actor_profile", "version": 9, )" + templates + "}");
  EXPECT_NE(error_of(dir / "v9.json").find("unsupported 'version' 9"), std::string::npos) << error_of(dir / "v9.json");
  write(dir / "damaged.json", R"({"format": "faceover.actor_profile", "version": 2, )" + templates +
                                  R"(, "mouth": {"neutral_height": 0.02, "open_height": 0.05, "close_height": 0.09}})");
  EXPECT_NE(error_of(dir / "damaged.json").find("mouth.open_height"), std::string::npos) << error_of(dir / "damaged.json");
  fs::remove_all(dir);
}

TEST(ActorProfile, CalibrationRoundTripsAndUnknownKeysAreKept) {
  const fs::path dir = temp_dir("calibration");
  ActorProfile p = sample_profile();
  p.nose_template = cv::Mat(17, 21, CV_8UC1, cv::Scalar(90));
  p.point_neutral = {{200, 150}, {260, 151}, {230.5, 183}, {400, 300}};
  p.mouth = {0.021, 0.071, 0.041};
  p.save(dir / "a.json");
  // Another application (the operator's) adds its own keys to the file.
  std::ifstream in(dir / "a.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  text.insert(text.find('{') + 1, R"("au_overrides": {"au12": {"gain": 1.5}}, "studio": [1, 2],)");
  write(dir / "a.json", text);
  ActorProfile q = ActorProfile::load(dir / "a.json");
  EXPECT_EQ(q.nose_template.size(), cv::Size(21, 17));
  EXPECT_DOUBLE_EQ(q.point_neutral.nose_px.y, 183);
  EXPECT_EQ(q.point_neutral.frame_size, cv::Size(400, 300));
  EXPECT_DOUBLE_EQ(q.mouth.neutral_height, 0.021);
  EXPECT_DOUBLE_EQ(q.mouth.open_height, 0.071);
  EXPECT_DOUBLE_EQ(q.mouth.close_height, 0.041);
  q.mouth.open_height = 0.08;  // the tracker changes what it owns, saves again
  q.save(dir / "a.json");
  std::ifstream again(dir / "a.json");
  const std::string saved((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
  EXPECT_NE(saved.find(R"("au_overrides")"), std::string::npos) << saved;
  EXPECT_NE(saved.find(R"("gain": 1.5)"), std::string::npos) << saved;
  EXPECT_NE(saved.find(R"("studio")"), std::string::npos) << saved;
  EXPECT_DOUBLE_EQ(ActorProfile::load(dir / "a.json").mouth.open_height, 0.08);
  fs::remove_all(dir);
}

TEST(ActorProfile, MouthAuThresholdsRoundTripAndVersion2StillLoads) {
  const fs::path dir = temp_dir("mouth_aus");
  ActorProfile p = sample_profile();
  p.mouth_aus = MouthAuThresholds{0.61, 0.4, 0.09, 0.7};
  p.save(dir / "a.json");
  const ActorProfile q = ActorProfile::load(dir / "a.json");
  ASSERT_TRUE(q.mouth_aus.has_value());
  EXPECT_DOUBLE_EQ(q.mouth_aus->stretch_width, 0.61);
  EXPECT_DOUBLE_EQ(q.mouth_aus->pucker_max_width, 0.4);
  EXPECT_DOUBLE_EQ(q.mouth_aus->pucker_min_height, 0.09);
  EXPECT_DOUBLE_EQ(q.mouth_aus->pucker_min_aspect, 0.7);
  // The tracker honours them (and reports them back in its profile).
  const FaceTracker tracker({}, q);
  EXPECT_DOUBLE_EQ(tracker.config().mouth.stretch_width, 0.61);
  EXPECT_DOUBLE_EQ(tracker.config().mouth.pucker_min_aspect, 0.7);
  ASSERT_TRUE(tracker.profile().mouth_aus.has_value());
  EXPECT_DOUBLE_EQ(tracker.profile().mouth_aus->pucker_min_height, 0.09);
  // A version-2 file (written before the thresholds were stored) loads without them, and
  // the tracker's configuration applies.
  keep_fixed_names(dir / "a.json");
  const std::string templates = R"("templates": {"left": "a.left_eye.png", "right": "a.right_eye.png", "eye_separation_px": 40})";
  write(dir / "v2.json", R"({"format": "faceover.actor_profile", "version": 2, )" + templates + "}");
  const ActorProfile old = ActorProfile::load(dir / "v2.json");
  EXPECT_FALSE(old.mouth_aus.has_value());
  EXPECT_DOUBLE_EQ(FaceTracker({}, old).config().mouth.stretch_width, TrackerConfig{}.mouth.stretch_width);
  // Damaged thresholds are refused with the field.
  write(dir / "bad.json", R"({"format": "faceover.actor_profile", "version": 3, )" + templates +
                              R"(, "mouth_aus": {"au20_stretch_width": 0.6}})");
  EXPECT_NE(error_of(dir / "bad.json").find("mouth_aus.au16_pucker_max_width"), std::string::npos) << error_of(dir / "bad.json");
  write(dir / "neg.json", R"({"format": "faceover.actor_profile", "version": 3, )" + templates +
                              R"(, "mouth_aus": {"au20_stretch_width": -1, "au16_pucker_max_width": 0.4, "au16_pucker_min_height": 0.1, "au16_pucker_min_aspect": 0.5}})");
  EXPECT_NE(error_of(dir / "neg.json").find("mouth_aus"), std::string::npos) << error_of(dir / "neg.json");
  fs::remove_all(dir);
}

// neutral.yaw_delta (δ₀, issue 12 session 9) is written by save(); a profile written
// before it loads with δ₀ = 0, a damaged one is refused with the field's name.
TEST(ActorProfile, NeutralYawDeltaIsOptionalAndMustBeANumber) {
  const fs::path dir = temp_dir("yaw_delta");
  sample_profile().save(dir / "a.json");
  keep_fixed_names(dir / "a.json");
  const std::string head = R"({"format": "faceover.actor_profile", "version": 3, "templates": {"left": "a.left_eye.png", "right": "a.right_eye.png", "eye_separation_px": 40}, "neutral": {"head_width_px": 140, "head_depth_px": 111, "eye_separation_px": 60, "bridge_of_nose_px": [230.5, 150.25])";
  write(dir / "old.json", head + "}}");
  EXPECT_DOUBLE_EQ(ActorProfile::load(dir / "old.json").neutral.delta, 0.0);
  EXPECT_DOUBLE_EQ(ActorProfile::load(dir / "old.json").neutral.head_width_px, 140);
  write(dir / "new.json", head + R"(, "yaw_delta": -0.02}})");
  EXPECT_DOUBLE_EQ(ActorProfile::load(dir / "new.json").neutral.delta, -0.02);
  write(dir / "bad.json", head + R"(, "yaw_delta": "left"}})");
  EXPECT_NE(error_of(dir / "bad.json").find("neutral.yaw_delta"), std::string::npos) << error_of(dir / "bad.json");
  fs::remove_all(dir);
}

// lip_corners (the AU12 calibration, issue 12 session 11) round-trips, is optional (a
// profile written before it loads without it) and is refused with the field when damaged.
TEST(ActorProfile, LipCornerCalibrationRoundTripsIsOptionalAndIsCheckedByField) {
  const fs::path dir = temp_dir("lip_corners");
  ActorProfile p = sample_profile();
  EXPECT_FALSE(p.lip_corners.has_value());
  p.save(dir / "none.json");
  EXPECT_FALSE(ActorProfile::load(dir / "none.json").lip_corners.has_value());
  p.lip_corners = LipCornerCalibration{0.74, 0.81, 0.06};
  p.save(dir / "a.json");
  const ActorProfile q = ActorProfile::load(dir / "a.json");
  ASSERT_TRUE(q.lip_corners.has_value());
  EXPECT_DOUBLE_EQ(q.lip_corners->neutral_width, 0.74);
  EXPECT_DOUBLE_EQ(q.lip_corners->threshold, 0.81);
  EXPECT_DOUBLE_EQ(q.lip_corners->c, 0.06);
  // The tracker starts from it and reports it back until it has tracked a frame.
  const FaceTracker tracker({}, q);
  ASSERT_TRUE(tracker.profile().lip_corners.has_value());
  EXPECT_DOUBLE_EQ(tracker.profile().lip_corners->threshold, 0.81);
  keep_fixed_names(dir / "a.json");
  const std::string head = R"({"format": "faceover.actor_profile", "version": 3, "templates": {"left": "a.left_eye.png", "right": "a.right_eye.png", "eye_separation_px": 40})";
  write(dir / "missing.json", head + R"(, "lip_corners": {"neutral_width": 0.7, "au12_c": 0.06}})");
  EXPECT_NE(error_of(dir / "missing.json").find("lip_corners.au12_threshold"), std::string::npos) << error_of(dir / "missing.json");
  write(dir / "zero.json", head + R"(, "lip_corners": {"neutral_width": 0.7, "au12_threshold": 0, "au12_c": 0.06}})");
  EXPECT_NE(error_of(dir / "zero.json").find("lip_corners"), std::string::npos) << error_of(dir / "zero.json");
  fs::remove_all(dir);
}

TEST(ActorProfile, SavingWithoutTemplatesIsAnError) {
  const fs::path dir = temp_dir("empty");
  EXPECT_THROW(ActorProfile{}.save(dir / "x.json"), faceover::Error);
  EXPECT_FALSE(fs::exists(dir / "x.json"));
  fs::remove_all(dir);
}

// A save that fails after the new images are written but before the JSON is replaced
// (here: a kept key that is not JSON) leaves the previous profile loading whole, with
// its own templates; a save that succeeds removes the images nothing names any more.
TEST(ActorProfile, AFailedSaveLeavesThePreviousProfileWhole) {
  const fs::path dir = temp_dir("failed_save");
  const ActorProfile before = sample_profile();
  before.save(dir / "actor.json");
  ActorProfile changed = sample_profile();  // new random templates
  ASSERT_GT(cv::norm(before.templates.left, changed.templates.left, cv::NORM_INF), 0.0);
  changed.unknown_keys_json = "{ not json";
  EXPECT_THROW(changed.save(dir / "actor.json"), faceover::Error);
  const ActorProfile after = ActorProfile::load(dir / "actor.json");
  EXPECT_EQ(cv::norm(before.templates.left, after.templates.left, cv::NORM_INF), 0.0) << "the old left template was replaced";
  EXPECT_EQ(cv::norm(before.templates.right, after.templates.right, cv::NORM_INF), 0.0) << "the old right template was replaced";

  changed.unknown_keys_json.clear();
  changed.save(dir / "actor.json");
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir)) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 2) << "only the two templates the new JSON names are left";
  const ActorProfile now = ActorProfile::load(dir / "actor.json");
  EXPECT_EQ(cv::norm(changed.templates.left, now.templates.left, cv::NORM_INF), 0.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace faceover::tracker
