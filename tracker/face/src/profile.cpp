#include "faceover/tracker/profile.h"

#include <cstdio>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "faceover/support/atomic_file.h"
#include "faceover/support/read_file.h"
#include "faceover/support/error.h"

namespace faceover::tracker {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kFacsOfDetector[kWrinkleDetectorCount] = {2, 4, 9, 12, 6};
// The top-level keys this tracker reads and writes; every other key is the caller's.
const std::set<std::string> kOwnedKeys{"format", "version", "templates", "neutral", "skin", "detectors", "point_pose", "mouth", "mouth_aus", "lip_corners"};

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

cv::Mat read_png(const fs::path& p, const fs::path& profile, const ActorProfile::ReadFile& read_file) {
  const std::optional<std::string> read = read_file(p);
  if (!read) fail(profile, "cannot read eye template " + p.string());
  const std::string& bytes = *read;
  cv::Mat img = cv::imdecode(cv::Mat(1, int(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                             cv::IMREAD_GRAYSCALE);
  if (img.empty()) fail(profile, "eye template " + p.string() + " is not a readable image");
  return img;
}

}  // namespace

ActorProfile ActorProfile::load(const fs::path& path) {
  const std::optional<std::string> text = read_file_bytes(path);
  if (!text) fail(path, "cannot open for reading");
  return parse(*text, path, read_file_bytes);
}

ActorProfile ActorProfile::parse(std::string_view text, const fs::path& path, const ReadFile& read_file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    fail(path, std::string("not valid JSON (") + e.what() + ")");
  }
  if (get<std::string>(j, "format", path, "") != "faceover.actor_profile") fail(path, "field 'format' is not faceover.actor_profile");
  const int version = get<int>(j, "version", path, "");
  if (version == 1)
    fail(path, "version 1 was written by an older tracker (no nose template, no mouth calibration); calibrate the actor again");
  if (version < kOldestProfileVersion || version > kProfileVersion)
    fail(path, "unsupported 'version' " + std::to_string(version) + " (this tracker reads versions " +
                   std::to_string(kOldestProfileVersion) + " to " + std::to_string(kProfileVersion) + ")");
  ActorProfile p;
  const json& t = j.contains("templates") ? j["templates"] : json();
  const fs::path dir = path.parent_path();
  p.templates.left = read_png(dir / get<std::string>(t, "left", path, "templates."), path, read_file);
  p.templates.right = read_png(dir / get<std::string>(t, "right", path, "templates."), path, read_file);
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
    // δ₀ (where the sides sit for the cylinder yaw), written since issue 12 session 9; an
    // older profile lacks it and is read as δ₀ = 0: sides symmetric about the bridge.
    if (n.contains("yaw_delta")) p.neutral.delta = get<double>(n, "yaw_delta", path, "neutral.");
  }
  if (j.contains("skin")) {
    const json& s = j["skin"];
    const auto m = get<std::vector<double>>(s, "mean_ycbcr", path, "skin.");
    if (m.size() != 3) fail(path, "field 'skin.mean_ycbcr' must be [Y, Cb, Cr]");
    const double dmax = get<double>(s, "max_distance", path, "skin.");
    if (!(dmax > 0)) fail(path, "field 'skin.max_distance' must be > 0");
    p.skin = SkinModel({m[0], m[1], m[2]}, dmax, get<double>(s, "luma_weight", path, "skin."));
  }
  if (j.contains("point_pose")) {
    const json& pp = j["point_pose"];
    p.nose_template = read_png(dir / get<std::string>(pp, "nose_template", path, "point_pose."), path, read_file);
    auto pt = [&](const char* key) {
      const auto v = get<std::vector<double>>(pp, key, path, "point_pose.");
      if (v.size() != 2) fail(path, std::string("field 'point_pose.") + key + "' must be [x, y]");
      return cv::Point2d(v[0], v[1]);
    };
    p.point_neutral.right_eye_px = pt("right_eye_px");
    p.point_neutral.left_eye_px = pt("left_eye_px");
    p.point_neutral.nose_px = pt("nose_px");
    const auto fs_ = get<std::vector<int>>(pp, "frame_size", path, "point_pose.");
    if (fs_.size() != 2 || fs_[0] <= 0 || fs_[1] <= 0) fail(path, "field 'point_pose.frame_size' must be [w, h] > 0");
    p.point_neutral.frame_size = {fs_[0], fs_[1]};
    if (!p.point_neutral.valid()) fail(path, "field 'point_pose' has coincident eyes");
  }
  if (j.contains("mouth")) {
    const json& m = j["mouth"];
    p.mouth.neutral_height = get<double>(m, "neutral_height", path, "mouth.");
    p.mouth.open_height = get<double>(m, "open_height", path, "mouth.");
    p.mouth.close_height = get<double>(m, "close_height", path, "mouth.");
    if (!p.mouth.valid()) fail(path, "fields 'mouth.open_height'/'mouth.close_height' must be > 0 with close <= open");
  }
  if (j.contains("lip_corners")) {
    const json& l = j["lip_corners"];
    LipCornerCalibration c;
    c.neutral_width = get<double>(l, "neutral_width", path, "lip_corners.");
    c.threshold = get<double>(l, "au12_threshold", path, "lip_corners.");
    c.c = get<double>(l, "au12_c", path, "lip_corners.");
    if (!c.valid()) fail(path, "fields 'lip_corners.neutral_width'/'au12_threshold'/'au12_c' must be > 0");
    p.lip_corners = c;
  }
  if (version >= 3 && j.contains("mouth_aus")) {
    const json& m = j["mouth_aus"];
    MouthAuThresholds t;
    t.stretch_width = get<double>(m, "au20_stretch_width", path, "mouth_aus.");
    t.pucker_max_width = get<double>(m, "au16_pucker_max_width", path, "mouth_aus.");
    t.pucker_min_height = get<double>(m, "au16_pucker_min_height", path, "mouth_aus.");
    t.pucker_min_aspect = get<double>(m, "au16_pucker_min_aspect", path, "mouth_aus.");
    if (!t.valid()) fail(path, "fields 'mouth_aus.*' must all be > 0");
    p.mouth_aus = t;
  }
  json unknown = json::object();
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!kOwnedKeys.count(it.key())) unknown[it.key()] = it.value();
  p.unknown_keys_json = unknown.dump();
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

namespace {
// Removes this profile's template images (<stem>.<role>[.<hash>].png, the older
// unhashed names included) that the JSON just written does not name. Best effort: an
// image that cannot be removed is only a leftover file.
void remove_stale_images(const fs::path& path, const std::set<std::string>& keep) {
  const std::string stem = path.stem().string();
  std::error_code ec;
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (keep.count(n) || e.path().extension() != ".png") continue;
    for (const char* role : {".left_eye.", ".right_eye.", ".nose."})
      if (n.rfind(stem + role, 0) == 0 && n.size() > stem.size()) {
        const std::string rest = n.substr(stem.size() + std::string(role).size());
        // "png" (the old fixed name) or "<16 hex digits>.png"
        if (rest == "png" || (rest.size() == 20 && rest.find_first_not_of("0123456789abcdef") == 16)) {
          fs::remove(e.path(), ec);
          break;
        }
      }
  }
}
}  // namespace

void ActorProfile::save(const fs::path& path) const {
  if (!templates.valid()) fail(path, "cannot save: no valid eye templates");
  const std::string stem = path.stem().string();
  // Each image is named after its content (<stem>.<role>.<hash>.png), so writing a new
  // profile over an old one never touches the images the old JSON names: if the save
  // fails before the JSON is replaced, the old profile still loads whole. Images no
  // JSON names any more are removed once the new JSON is in place.
  std::set<std::string> written;
  auto png = [&](const cv::Mat& img, const std::string& role) {
    std::vector<uchar> buf;
    if (!cv::imencode(".png", img, buf)) fail(path, "cannot encode the " + role + " template");
    const std::string_view bytes(reinterpret_cast<const char*>(buf.data()), buf.size());
    char hash[17];
    std::snprintf(hash, sizeof hash, "%016zx", std::hash<std::string_view>{}(bytes));
    const std::string name = stem + "." + role + "." + hash + ".png";
    faceover::write_file_atomic(path.parent_path() / name, bytes);
    written.insert(name);
    return name;
  };
  const std::string left_name = png(templates.left, "left_eye");
  const std::string right_name = png(templates.right, "right_eye");
  const bool with_nose = !nose_template.empty() && point_neutral.valid();
  const std::string nose_name = with_nose ? png(nose_template, "nose") : std::string();
  json j = json::object();
  if (!unknown_keys_json.empty()) {
    try {
      j = json::parse(unknown_keys_json);
    } catch (const json::exception&) {
      fail(path, "cannot save: the kept unknown keys are not valid JSON");
    }
    if (!j.is_object()) fail(path, "cannot save: the kept unknown keys are not a JSON object");
    for (const auto& k : kOwnedKeys) j.erase(k);
  }
  j["format"] = "faceover.actor_profile";
  j["version"] = kProfileVersion;
  if (with_nose)
    j["point_pose"] = {{"nose_template", nose_name},
                       {"right_eye_px", {point_neutral.right_eye_px.x, point_neutral.right_eye_px.y}},
                       {"left_eye_px", {point_neutral.left_eye_px.x, point_neutral.left_eye_px.y}},
                       {"nose_px", {point_neutral.nose_px.x, point_neutral.nose_px.y}},
                       {"frame_size", {point_neutral.frame_size.width, point_neutral.frame_size.height}}};
  if (mouth.valid())
    j["mouth"] = {{"neutral_height", mouth.neutral_height},
                  {"open_height", mouth.open_height},
                  {"close_height", mouth.close_height}};
  if (mouth_aus && mouth_aus->valid())
    j["mouth_aus"] = {{"au20_stretch_width", mouth_aus->stretch_width},
                      {"au16_pucker_max_width", mouth_aus->pucker_max_width},
                      {"au16_pucker_min_height", mouth_aus->pucker_min_height},
                      {"au16_pucker_min_aspect", mouth_aus->pucker_min_aspect}};
  if (lip_corners && lip_corners->valid())
    j["lip_corners"] = {{"neutral_width", lip_corners->neutral_width},
                        {"au12_threshold", lip_corners->threshold},
                        {"au12_c", lip_corners->c}};
  j["templates"] = {{"left", left_name}, {"right", right_name}, {"eye_separation_px", templates.eye_separation_px}};
  if (neutral.valid())
    j["neutral"] = {{"head_width_px", neutral.head_width_px},
                    {"head_depth_px", neutral.head_depth_px},
                    {"eye_separation_px", neutral.eye_separation_px},
                    {"bridge_of_nose_px", {neutral.bridge_of_nose_px.x, neutral.bridge_of_nose_px.y}},
                    {"yaw_delta", neutral.delta}};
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
  remove_stale_images(path, written);
}

}  // namespace faceover::tracker
