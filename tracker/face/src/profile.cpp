#include "faceover/tracker/profile.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "faceover/support/atomic_file.h"
#include "faceover/support/error.h"

namespace faceover::tracker {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kFacsOfDetector[kWrinkleDetectorCount] = {2, 4, 9, 12, 6};

[[noreturn]] void fail(const fs::path& p, const std::string& what) {
  throw faceover::Error("actor profile " + p.string() + ": " + what);
}

template <typename T>
T get(const json& j, const char* key, const fs::path& p, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) fail(p, "missing field '" + where + key + "'");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    fail(p, "field '" + where + key + "' has the wrong type");
  }
}

cv::Mat read_png(const fs::path& p, const fs::path& profile) {
  std::ifstream in(p, std::ios::binary);
  if (!in) fail(profile, "cannot read eye template " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  cv::Mat img = cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                             cv::IMREAD_GRAYSCALE);
  if (img.empty()) fail(profile, "eye template " + p.string() + " is not a readable image");
  return img;
}

}  // namespace

ActorProfile ActorProfile::load(const fs::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, "cannot open for reading");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    fail(path, std::string("not valid JSON (") + e.what() + ")");
  }
  if (get<std::string>(j, "format", path, "") != "faceover.actor_profile") fail(path, "field 'format' is not faceover.actor_profile");
  if (get<int>(j, "version", path, "") != 1) fail(path, "unsupported 'version' (expected 1)");
  ActorProfile p;
  const json& t = j.contains("templates") ? j["templates"] : json();
  const fs::path dir = path.parent_path();
  p.templates.left = read_png(dir / get<std::string>(t, "left", path, "templates."), path);
  p.templates.right = read_png(dir / get<std::string>(t, "right", path, "templates."), path);
  p.templates.eye_separation_px = get<double>(t, "eye_separation_px", path, "templates.");
  if (!p.templates.valid()) fail(path, "field 'templates.eye_separation_px' must be > 0");

  if (j.contains("neutral")) {
    const json& n = j["neutral"];
    p.neutral.head_width_px = get<double>(n, "head_width_px", path, "neutral.");
    p.neutral.head_depth_px = get<double>(n, "head_depth_px", path, "neutral.");
    p.neutral.eye_separation_px = get<double>(n, "eye_separation_px", path, "neutral.");
    const auto bn = get<std::vector<double>>(n, "bridge_of_nose_px", path, "neutral.");
    if (bn.size() != 2) fail(path, "field 'neutral.bridge_of_nose_px' must be [x, y]");
    p.neutral.bridge_of_nose_px = {bn[0], bn[1]};
  }
  if (j.contains("skin")) {
    const json& s = j["skin"];
    const auto m = get<std::vector<double>>(s, "mean_ycbcr", path, "skin.");
    if (m.size() != 3) fail(path, "field 'skin.mean_ycbcr' must be [Y, Cb, Cr]");
    const double dmax = get<double>(s, "max_distance", path, "skin.");
    if (!(dmax > 0)) fail(path, "field 'skin.max_distance' must be > 0");
    p.skin = SkinModel({m[0], m[1], m[2]}, dmax, get<double>(s, "luma_weight", path, "skin."));
  }
  if (j.contains("detectors")) {
    const json& d = j["detectors"];
    if (!d.is_array() || d.size() != kWrinkleDetectorCount) fail(path, "field 'detectors' must list 5 detectors");
    for (std::size_t i = 0; i < kWrinkleDetectorCount; ++i) {
      if (get<int>(d[i], "au", path, "detectors[].") != kFacsOfDetector[i])
        fail(path, "detectors[" + std::to_string(i) + "].au must be " + std::to_string(kFacsOfDetector[i]));
      p.detectors[i].threshold = get<double>(d[i], "threshold", path, "detectors[].");
      p.detectors[i].c = get<double>(d[i], "c", path, "detectors[].");
    }
    p.has_detectors = true;
  }
  return p;
}

void ActorProfile::save(const fs::path& path) const {
  if (!templates.valid()) fail(path, "cannot save: no valid eye templates");
  const std::string stem = path.stem().string();
  const std::string left_name = stem + ".left_eye.png", right_name = stem + ".right_eye.png";
  auto png = [&](const cv::Mat& img, const std::string& name) {
    std::vector<uchar> buf;
    if (!cv::imencode(".png", img, buf)) fail(path, "cannot encode " + name);
    faceover::write_file_atomic(path.parent_path() / name, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
  };
  png(templates.left, left_name);
  png(templates.right, right_name);
  json j;
  j["format"] = "faceover.actor_profile";
  j["version"] = 1;
  j["templates"] = {{"left", left_name}, {"right", right_name}, {"eye_separation_px", templates.eye_separation_px}};
  if (neutral.valid())
    j["neutral"] = {{"head_width_px", neutral.head_width_px},
                    {"head_depth_px", neutral.head_depth_px},
                    {"eye_separation_px", neutral.eye_separation_px},
                    {"bridge_of_nose_px", {neutral.bridge_of_nose_px.x, neutral.bridge_of_nose_px.y}}};
  if (skin.ready()) {
    const auto m = skin.mean_ycbcr();
    j["skin"] = {{"mean_ycbcr", {m[0], m[1], m[2]}}, {"max_distance", skin.max_distance()}, {"luma_weight", skin.luma_weight()}};
  }
  if (has_detectors) {
    json d = json::array();
    for (std::size_t i = 0; i < kWrinkleDetectorCount; ++i)
      d.push_back({{"au", kFacsOfDetector[i]}, {"threshold", detectors[i].threshold}, {"c", detectors[i].c}});
    j["detectors"] = d;
  }
  faceover::write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace faceover::tracker
