#include "faceover/anim/au_overrides.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "faceover/support/atomic_file.h"
#include "faceover/support/error.h"

namespace faceover::anim {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw Error("actor profile " + source + ": " + what);
}

double number(const json& o, const char* key, const std::string& where, const std::string& source, double fallback) {
  if (!o.contains(key)) return fallback;
  const json& v = o.at(key);
  if (!v.is_number()) fail(source, where + "." + key + " must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(source, where + "." + key + " must be finite");
  return d;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json parse_object(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    fail(source, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) fail(source, "not a JSON object");
  return j;
}

}  // namespace

double AuResponse::apply(double x) const {
  if (std::isnan(x)) return x;
  if (mute) return 0.0;
  if (is_identity()) return x;  // bit-exact: a profile without overrides changes nothing
  const double v = std::clamp(std::max(x + offset, 0.0) * gain, 0.0, 1.0);
  return 1.0 - std::pow(1.0 - v, gamma);
}

bool AuResponse::is_identity() const { return !mute && gain == 1.0 && offset == 0.0 && gamma == 1.0; }

AuResponse& AuOverrides::for_au(int facs) {
  const auto i = tracked_au_index(facs);
  if (!i) throw Error("AU" + std::to_string(facs) + " is not one the tracker reports (2, 4, 6, 9, 12, 16, 20, 26)");
  return au[static_cast<size_t>(*i)];
}

const AuResponse& AuOverrides::for_au(int facs) const { return const_cast<AuOverrides*>(this)->for_au(facs); }

bool AuOverrides::is_identity() const {
  return !max_latency_frames && std::all_of(au.begin(), au.end(), [](const AuResponse& r) { return r.is_identity() && !r.rise_s; });
}

void AuOverrides::configure(DynamicsConfig& dynamics) const {
  for (int i = 0; i < kTrackedAuCount; ++i)
    if (au[static_cast<size_t>(i)].rise_s) dynamics.rise_s[channel_index(au_channel(i))] = *au[static_cast<size_t>(i)].rise_s;
  if (max_latency_frames) dynamics.max_latency_frames = *max_latency_frames;
}

int AuOverrides::natural_delay_frames(int index, double fps, const DynamicsConfig& base) const {
  DynamicsConfig d = base;
  configure(d);
  return natural_half_length(d.rise_s[channel_index(au_channel(index))], fps);
}

int AuOverrides::chain_latency_frames(double fps, const DynamicsConfig& base) const {
  DynamicsConfig d = base;
  configure(d);
  int latency = 0;
  for (double r : d.rise_s) latency = std::max(latency, natural_half_length(r, fps));
  return std::min(latency, d.max_latency_frames);
}

AuOverrides au_overrides_from_profile_json(const std::string& profile_json, const std::string& source) {
  const json j = parse_object(profile_json, source);
  AuOverrides out;
  if (!j.contains(kAuOverridesKey)) return out;
  const json& o = j.at(kAuOverridesKey);
  const std::string root = kAuOverridesKey;
  if (!o.is_object()) fail(source, root + " must be an object");
  if (!o.contains("version") || !o.at("version").is_number_integer())
    fail(source, root + ".version is missing (expected " + std::to_string(kAuOverridesVersion) + ")");
  if (o.at("version").get<int>() != kAuOverridesVersion)
    fail(source, root + ".version " + std::to_string(o.at("version").get<int>()) + " is not supported (expected " +
                     std::to_string(kAuOverridesVersion) + "; written by another faceover version)");
  if (o.contains("max_latency_frames")) {
    const json& m = o.at("max_latency_frames");
    if (!m.is_number_integer() || m.get<int>() < 0 || m.get<int>() > 60)
      fail(source, root + ".max_latency_frames must be an integer 0..60");
    out.max_latency_frames = m.get<int>();
  }
  if (o.contains("aus")) {
    const json& aus = o.at("aus");
    if (!aus.is_object()) fail(source, root + ".aus must be an object keyed by FACS number");
    for (const auto& [key, v] : aus.items()) {
      const std::string where = root + ".aus." + key;
      int facs = 0;
      try {
        size_t used = 0;
        facs = std::stoi(key, &used);
        if (used != key.size()) throw std::invalid_argument(key);
      } catch (const std::exception&) {
        fail(source, where + ": '" + key + "' is not a FACS number");
      }
      const auto idx = tracked_au_index(facs);
      if (!idx) fail(source, where + ": AU" + key + " is not one the tracker reports (2, 4, 6, 9, 12, 16, 20, 26)");
      if (!v.is_object()) fail(source, where + " must be an object");
      AuResponse r;
      if (v.contains("mute")) {
        if (!v.at("mute").is_boolean()) fail(source, where + ".mute must be true or false");
        r.mute = v.at("mute").get<bool>();
      }
      r.gain = number(v, "gain", where, source, 1.0);
      r.offset = number(v, "offset", where, source, 0.0);
      r.gamma = number(v, "gamma", where, source, 1.0);
      if (r.gain < 0) fail(source, where + ".gain must be >= 0");
      if (r.offset < -1 || r.offset > 1) fail(source, where + ".offset must be within -1..1");
      if (!(r.gamma > 0)) fail(source, where + ".gamma must be > 0");
      if (v.contains("rise_s")) {
        const double rise = number(v, "rise_s", where, source, 0.0);
        if (rise < 0 || rise > 5) fail(source, where + ".rise_s must be within 0..5 seconds");
        r.rise_s = rise;
      }
      out.au[static_cast<size_t>(*idx)] = r;
    }
  }
  return out;
}

AuOverrides load_au_overrides(const fs::path& profile) {
  return au_overrides_from_profile_json(read_text(profile), profile.string());
}

std::string au_overrides_to_json(const AuOverrides& overrides) {
  json o;
  o["version"] = kAuOverridesVersion;
  if (overrides.max_latency_frames) o["max_latency_frames"] = *overrides.max_latency_frames;
  json aus = json::object();
  for (int i = 0; i < kTrackedAuCount; ++i) {
    const AuResponse& r = overrides.au[static_cast<size_t>(i)];
    if (r.is_identity() && !r.rise_s) continue;
    json a = {{"mute", r.mute}, {"gain", r.gain}, {"offset", r.offset}, {"gamma", r.gamma}};
    if (r.rise_s) a["rise_s"] = *r.rise_s;
    aus[std::to_string(kTrackedAus[static_cast<size_t>(i)])] = a;
  }
  o["aus"] = aus;
  return o.dump(2);
}

std::string profile_json_with_au_overrides(const std::string& profile_json, const AuOverrides& overrides,
                                           const std::string& source) {
  json j = profile_json.empty() ? json::object() : parse_object(profile_json, source);
  j[kAuOverridesKey] = json::parse(au_overrides_to_json(overrides));
  std::string text = j.dump(2) + "\n";
  (void)au_overrides_from_profile_json(text, source);
  return text;
}

void save_au_overrides(const fs::path& profile, const AuOverrides& overrides) {
  write_file_atomic(profile, profile_json_with_au_overrides(read_text(profile), overrides, profile.string()));
}

}  // namespace faceover::anim
