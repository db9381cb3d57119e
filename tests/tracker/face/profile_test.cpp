#include "faceover/tracker/profile.h"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

#include "faceover/support/error.h"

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
  p.skin = SkinModel({150, 100, 160}, 22.5, 0.25);
  p.has_detectors = true;
  for (std::size_t i = 0; i < kWrinkleDetectorCount; ++i) p.detectors[i] = {10.0 + double(i), 2.5};
  return p;
}

TEST(ActorProfile, SaveThenLoadRoundTrips) {
  const fs::path dir = temp_dir("roundtrip");
  const ActorProfile p = sample_profile();
  p.save(dir / "actor.json");
  EXPECT_TRUE(fs::exists(dir / "actor.left_eye.png"));
  EXPECT_TRUE(fs::exists(dir / "actor.right_eye.png"));
  const ActorProfile q = ActorProfile::load(dir / "actor.json");
  EXPECT_EQ(cv::norm(p.templates.left, q.templates.left, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(p.templates.right, q.templates.right, cv::NORM_INF), 0.0);
  EXPECT_DOUBLE_EQ(q.templates.eye_separation_px, 40);
  EXPECT_DOUBLE_EQ(q.neutral.head_width_px, 140);
  EXPECT_DOUBLE_EQ(q.neutral.head_depth_px, 111);
  EXPECT_DOUBLE_EQ(q.neutral.bridge_of_nose_px.y, 150.25);
  EXPECT_DOUBLE_EQ(q.neutral.eye_separation_px, 60);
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
  write(dir / "no_es.json",
        R"({"format": "faceover.actor_profile", "version": 1, "templates": {"left": "ok.left_eye.png", "right": "ok.right_eye.png"}})");
  EXPECT_NE(error_of(dir / "no_es.json").find("templates.eye_separation_px"), std::string::npos);
  write(dir / "no_png.json",
        R"({"format": "faceover.actor_profile", "version": 1, "templates": {"left": "gone.png", "right": "ok.right_eye.png", "eye_separation_px": 40}})");
  EXPECT_NE(error_of(dir / "no_png.json").find("gone.png"), std::string::npos);
  write(dir / "bad_type.json",
        R"({"format": "faceover.actor_profile", "version": 1, "templates": {"left": "ok.left_eye.png", "right": "ok.right_eye.png", "eye_separation_px": "forty"}})");
  EXPECT_NE(error_of(dir / "bad_type.json").find("wrong type"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ActorProfile, SavingWithoutTemplatesIsAnError) {
  const fs::path dir = temp_dir("empty");
  EXPECT_THROW(ActorProfile{}.save(dir / "x.json"), faceover::Error);
  EXPECT_FALSE(fs::exists(dir / "x.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace faceover::tracker
