#include "faceover/anim/track_csv.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>

#include "faceover/support/error.h"

namespace faceover::anim {

namespace {

constexpr std::array<std::string_view, 19> kColumns = {
    "frame", "found", "left_eye_x", "left_eye_y", "right_eye_x", "right_eye_y", "yaw_deg", "pitch_deg", "roll_deg",
    "mouth_width", "mouth_height", "au2", "au4", "au6", "au9", "au12", "au16", "au20", "au26"};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? "" : s.substr(b, e - b + 1);
  }
  return out;
}

}  // namespace

std::vector<TrackRow> parse_track_csv(const std::string& text, const std::string& source, const faceover::FrameRate& rate) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  std::vector<TrackRow> rows;
  bool header = false;
  // Optional columns faceover-track also writes: the camera's sequence, capture time and
  // the tracker's confidence.
  std::optional<size_t> col_sequence, col_timestamp, col_confidence;
  std::array<std::optional<size_t>, 8> col_activation{};
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const auto cells = split(line);
    auto fail = [&](size_t col, const std::string& what) {
      return Error(source + ":" + std::to_string(n) + ": column " +
                   (col < kColumns.size() ? std::string(kColumns[col]) : std::to_string(col + 1)) + ": " + what);
    };
    if (!header) {
      for (size_t c = 0; c < kColumns.size(); ++c)
        if (c >= cells.size() || cells[c] != kColumns[c])
          throw fail(c, "header must begin frame,found,left_eye_x,...,au26; found '" + (c < cells.size() ? cells[c] : std::string()) + "'");
      for (size_t c = kColumns.size(); c < cells.size(); ++c) {
        if (cells[c] == "sequence") col_sequence = c;
        if (cells[c] == "timestamp_ns") col_timestamp = c;
        if (cells[c] == "confidence") col_confidence = c;
        for (size_t a = 0; a < 8; ++a)
          if (cells[c] == "au" + std::to_string(kTrackedAus[a]) + "_activation") col_activation[a] = c;
      }
      header = true;
      continue;
    }
    if (cells.size() < kColumns.size())
      throw Error(source + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) + " columns; at least 19 expected");
    auto num = [&](size_t c, bool allow_empty) -> double {
      const std::string& s = cells[c];
      if (s.empty()) {
        if (allow_empty) return 0.0;
        throw fail(c, "empty");
      }
      double v = 0;
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc{} || p != s.data() + s.size() || !std::isfinite(v)) throw fail(c, "'" + s + "' is not a number");
      return v;
    };
    TrackRow r;
    {
      const std::string& s = cells[0];
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), r.frame);
      if (ec != std::errc{} || p != s.data() + s.size() || r.frame < 0) throw fail(0, "'" + s + "' is not a frame number >= 0");
      if (!rows.empty() && r.frame <= rows.back().frame) throw fail(0, "frame numbers must increase");
    }
    const double found = num(1, false);
    if (found != 0 && found != 1) throw fail(1, "must be 0 or 1");
    TrackSample& t = r.sample;
    t.found = found == 1;
    const bool opt = !t.found;
    const double deg = std::numbers::pi / 180.0;
    t.yaw_rad = num(6, opt) * deg;
    t.pitch_rad = num(7, opt) * deg;
    t.roll_rad = num(8, opt) * deg;
    for (size_t a = 0; a < 8; ++a) {
      // faceover-track's auN_activation (the level for mouth AUs) wins over the 0/1 column.
      const bool has_level = col_activation[a] && *col_activation[a] < cells.size() && !cells[*col_activation[a]].empty();
      const size_t c = has_level ? *col_activation[a] : 11 + a;
      const double v = num(c, opt);
      if (v < 0 || v > 1) throw fail(c, "AU activation must be within 0..1");
      t.au[a] = static_cast<float>(v);
    }
    t.confidence = t.found ? 1.0f : 0.0f;
    t.source_sequence = static_cast<uint64_t>(r.frame);
    t.source_timestamp_ns = static_cast<uint64_t>(r.frame) * rate.frame_duration_ns();
    auto optional_u64 = [&](std::optional<size_t> c, uint64_t& out) {
      if (!c || *c >= cells.size() || cells[*c].empty()) return;
      const std::string& v = cells[*c];
      uint64_t x = 0;
      auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
      if (ec != std::errc{} || p != v.data() + v.size())
        throw Error(source + ":" + std::to_string(n) + ": column " + (c == col_sequence ? "sequence" : "timestamp_ns") +
                    ": '" + v + "' is not a non-negative integer");
      out = x;
    };
    optional_u64(col_sequence, t.source_sequence);
    optional_u64(col_timestamp, t.source_timestamp_ns);
    if (col_confidence && *col_confidence < cells.size() && !cells[*col_confidence].empty()) {
      const double c = num(*col_confidence, false);
      if (c < 0 || c > 1)
        throw Error(source + ":" + std::to_string(n) + ": column confidence: must be within 0..1");
      t.confidence = static_cast<float>(c);
    }
    rows.push_back(r);
  }
  if (!header) throw Error(source + ": no header line (frame,found,left_eye_x,...)");
  return rows;
}

std::vector<TrackRow> read_track_csv(const std::filesystem::path& path, const faceover::FrameRate& rate) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open track CSV " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_track_csv(ss.str(), path.string(), rate);
}

}  // namespace faceover::anim
