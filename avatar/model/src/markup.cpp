// Photo mark-up: the 39-FDP subset, JSON I/O and validation.
#include "faceover/model/markup.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "faceover/mpeg4/fdp.h"
#include "faceover/support/atomic_file.h"
#include "faceover/support/error.h"

namespace faceover::model {
namespace {

// The face's right-side points that are marked; their left partners are mirrored.
const std::vector<std::string> kRightFace = {"3.6", "3.12", "3.8", "3.2", "3.4", "4.2", "4.4",
                                             "4.6", "8.4", "9.2", "2.14", "5.4"};
const std::vector<std::string> kMidline = {"2.1", "2.2", "8.1", "8.2", "9.3", "9.15", "11.1", "11.4", "11.6"};
// Marked on the side photo only (x is the midline's): the back of the skull.
const std::vector<std::string> kSideOnly = {"11.6"};
const std::vector<std::string> kRightEar = {"10.2", "10.4", "10.6"};

std::string describe(const std::string& id) {
  const auto& info = mpeg4::fdp(id);
  return id + " (" + std::string(info.description) + ")";
}

}  // namespace

const std::vector<std::string>& midline_fdps() { return kMidline; }
const std::vector<std::string>& ear_fdps() { return kRightEar; }
const std::vector<std::string>& side_only_fdps() { return kSideOnly; }

const std::vector<std::string>& side_marked_fdps() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> r = kMidline;
    r.insert(r.end(), kRightFace.begin(), kRightFace.end());
    r.insert(r.end(), kRightEar.begin(), kRightEar.end());
    return r;
  }();
  return v;
}

const std::vector<std::string>& front_marked_fdps() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> r;
    for (const auto& id : side_marked_fdps())
      if (std::find(kSideOnly.begin(), kSideOnly.end(), id) == kSideOnly.end()) r.push_back(id);
    return r;
  }();
  return v;
}

const std::vector<std::string>& conformance_fdps() {
  static const std::vector<std::string> v = [] {
    std::vector<std::string> r = side_marked_fdps();
    for (const auto& id : kRightFace) r.push_back(mpeg4::mirror(mpeg4::FdpId::parse(id)).to_string());
    for (const auto& id : kRightEar) r.push_back(mpeg4::mirror(mpeg4::FdpId::parse(id)).to_string());
    return r;
  }();
  return v;
}

namespace {

PhotoMarkup parse_photo(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": must be an object");
  PhotoMarkup p;
  if (j.contains("image")) {
    if (!j["image"].is_string()) throw Error(where + ".image: must be a string");
    p.image = j["image"].get<std::string>();
  }
  for (const char* key : {"width_px", "height_px"}) {
    if (!j.contains(key) || !j[key].is_number_integer()) throw Error(where + "." + key + ": missing or not an integer");
  }
  p.width_px = j["width_px"].get<int>();
  p.height_px = j["height_px"].get<int>();
  if (!j.contains("points") || !j["points"].is_object()) throw Error(where + ".points: missing or not an object");
  for (const auto& [id, v] : j["points"].items()) {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
      throw Error(where + ".points[\"" + id + "\"]: must be [x, y] in pixels");
    p.points_px[id] = {v[0].get<float>(), v[1].get<float>()};
  }
  return p;
}

nlohmann::json photo_json(const PhotoMarkup& p) {
  nlohmann::json j;
  j["image"] = p.image;
  j["width_px"] = p.width_px;
  j["height_px"] = p.height_px;
  nlohmann::json pts = nlohmann::json::object();
  for (const auto& [id, v] : p.points_px) pts[id] = {v.x, v.y};
  j["points"] = pts;
  return j;
}

void check_photo(const PhotoMarkup& p, const std::vector<std::string>& marked, const std::string& where) {
  if (p.width_px <= 0 || p.height_px <= 0 || p.width_px > 65536 || p.height_px > 65536)
    throw Error(where + ": image size " + std::to_string(p.width_px) + "x" + std::to_string(p.height_px) +
                " is not a valid size (1..65536 px)");
  const std::set<std::string> wanted(marked.begin(), marked.end());
  for (const auto& id : marked)
    if (!p.points_px.count(id)) throw Error(where + ": missing point " + describe(id));
  for (const auto& [id, v] : p.points_px) {
    if (!wanted.count(id)) {
      const auto fid = mpeg4::find_fdp(id);
      if (!fid) throw Error(where + ": \"" + id + "\" is not an MPEG-4 FDP id");
      const std::string partner = mpeg4::mirror(*fid).to_string();
      if (wanted.count(partner))
        throw Error(where + ": point " + describe(id) + " is on the face's left, which is mirrored from the right: mark " +
                    describe(partner) + " instead");
      if (std::find(kSideOnly.begin(), kSideOnly.end(), id) != kSideOnly.end())
        throw Error(where + ": point " + describe(id) + " is marked on the side photo only");
      throw Error(where + ": point " + describe(id) + " is not one of the 39 conformance FDPs (see docs/modelling.md)");
    }
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || v.x < 0 || v.y < 0 || v.x > static_cast<float>(p.width_px) ||
        v.y > static_cast<float>(p.height_px)) {
      std::ostringstream os;
      os << where << ": point " << describe(id) << " at (" << v.x << ", " << v.y << ") is outside the "
         << p.width_px << "x" << p.height_px << " image";
      throw Error(os.str());
    }
  }
  const glm::vec2 brow = p.points_px.at("11.1"), chin = p.points_px.at("2.1");
  if (chin.y - brow.y < 10.0f)
    throw Error(where + ": the chin (2.1) must be at least 10 px below the hairline (11.1); is the photo upside down?");
}

}  // namespace

void validate_markup(const Markup& m, const std::string& source) {
  if (m.colour_space.empty()) throw Error(source + ": colour_space is empty");
  check_photo(m.front, front_marked_fdps(), source + ": front photo");
  check_photo(m.side, side_marked_fdps(), source + ": side photo");
  // Front: the face's right is on the viewer's (image's) left of the midline.
  float x0 = 0;
  int n0 = 0;
  for (const auto& id : kMidline)
    if (m.front.points_px.count(id)) {
      x0 += m.front.points_px.at(id).x;
      ++n0;
    }
  x0 /= static_cast<float>(n0);
  std::vector<std::string> wrong;
  for (const auto& id : kRightFace)
    if (m.front.points_px.at(id).x >= x0) wrong.push_back(id);
  if (wrong.size() * 2 > kRightFace.size())
    throw Error(source + ": front photo: the face's right-side points (e.g. " + describe(wrong.front()) +
                ") are marked right of the midline, i.e. on the face's left side (or the photo is mirrored); mark the "
                "points on the face's own right, which is the image's left");
  if (!wrong.empty())
    throw Error(source + ": front photo: point " + describe(wrong.front()) +
                " is on the wrong side of the midline (face's right = image left)");
  // Side: a right profile faces the image's right, so the nose is right of the ear.
  const float nose = m.side.points_px.at("9.3").x;
  float ear = 0;
  for (const auto& id : kRightEar) ear += m.side.points_px.at(id).x;
  ear /= static_cast<float>(kRightEar.size());
  if (nose <= ear)
    throw Error(source + ": side photo: the nose tip (9.3) is left of the right ear (10.2/10.4/10.6): this is the "
                "face's left side or a mirrored photo; faceover needs the face's right side, facing the image's right "
                "(flip the photo horizontally and mark it again)");
  for (const auto& id : kMidline)
    if (id != "11.4" && id != "11.6" && m.side.points_px.at(id).x <= ear)
      throw Error(source + ": side photo: midline point " + describe(id) + " is behind the ear");
}

Markup parse_markup(const std::string& json_text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw Error(source + ": the top level must be an object");
  if (j.value("format", std::string()) != "faceover-markup")
    throw Error(source + ": \"format\" must be \"faceover-markup\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1)
    throw Error(source + ": \"version\" must be 1");
  Markup m;
  if (j.contains("colour_space")) {
    if (!j["colour_space"].is_string()) throw Error(source + ": colour_space must be a string");
    m.colour_space = j["colour_space"].get<std::string>();
  }
  if (!j.contains("front")) throw Error(source + ": missing \"front\"");
  if (!j.contains("side")) throw Error(source + ": missing \"side\"");
  m.front = parse_photo(j["front"], source + ": front");
  m.side = parse_photo(j["side"], source + ": side");
  if (j["side"].contains("facing") && j["side"]["facing"] != "right")
    throw Error(source + ": side.facing must be \"right\" (the face's right side, looking to the image's right)");
  validate_markup(m, source);
  return m;
}

Markup load_markup(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open the mark-up file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_markup(ss.str(), path.string());
}

std::string markup_to_json(const Markup& m) {
  nlohmann::json j;
  j["format"] = "faceover-markup";
  j["version"] = 1;
  j["colour_space"] = m.colour_space;
  j["front"] = photo_json(m.front);
  j["side"] = photo_json(m.side);
  j["side"]["facing"] = "right";
  return j.dump(2) + "\n";
}

void save_markup(const std::filesystem::path& path, const Markup& m) { write_file_atomic(path, markup_to_json(m)); }

}  // namespace faceover::model
