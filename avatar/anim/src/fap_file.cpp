#include "faceover/anim/fap_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "faceover/support/atomic_file.h"
#include "faceover/support/error.h"

namespace faceover::anim {

namespace {

std::string fps_token(double fps) {
  if (std::abs(fps - std::round(fps)) < 1e-9) return std::to_string(static_cast<long long>(std::llround(fps)));
  std::ostringstream s;
  s.precision(6);
  s << fps;
  return s.str();
}

std::string sanitise_name(const std::string& name) {
  std::string out;
  for (char c : name) out += (c == ' ' || c == '\t' || c == '\n' || c == '\r') ? '_' : c;
  return out;
}

}  // namespace

std::string format_fap(const FapFile& file) {
  if (file.name.empty()) throw Error(".fap writer: the name must not be empty");
  if (!(file.fps > 0)) throw Error(".fap writer: fps must be > 0");
  std::string out;
  out.reserve(64 + file.frames.size() * 400);
  out += file.version + " " + sanitise_name(file.name) + " " + fps_token(file.fps) + " " + std::to_string(file.frames.size()) + "\n";
  for (size_t i = 0; i < file.frames.size(); ++i) {
    const FapFileFrame& f = file.frames[i];
    if (f.mask.test(0) || f.mask.test(1))
      throw Error(".fap writer: frame " + std::to_string(i) + " masks FAP 1/2 (viseme/expression), which faceover does not write");
    for (int n = 0; n < mpeg4::kFapCount; ++n) {
      out += f.mask.test(static_cast<size_t>(n)) ? '1' : '0';
      out += n + 1 < mpeg4::kFapCount ? ' ' : '\n';
    }
    out += std::to_string(i);
    for (int n = 0; n < mpeg4::kFapCount; ++n) {
      if (!f.mask.test(static_cast<size_t>(n))) continue;
      const double v = f.value[static_cast<size_t>(n)];
      if (!std::isfinite(v)) throw Error(".fap writer: frame " + std::to_string(i) + " FAP " + std::to_string(n + 1) + " is not finite");
      out += ' ';
      out += std::to_string(std::llround(v));
    }
    out += '\n';
  }
  return out;
}

namespace {

struct TextLine {
  int number;
  std::vector<std::string_view> tokens;
};

std::vector<TextLine> split_lines(std::string_view text) {
  std::vector<TextLine> lines;
  int n = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view raw = text.substr(pos, end - pos);
    ++n;
    pos = end + 1;
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    TextLine l{n, {}};
    size_t i = 0;
    while (i < raw.size()) {
      while (i < raw.size() && (raw[i] == ' ' || raw[i] == '\t')) ++i;
      size_t j = i;
      while (j < raw.size() && raw[j] != ' ' && raw[j] != '\t') ++j;
      if (j > i) l.tokens.push_back(raw.substr(i, j - i));
      i = j;
    }
    if (!l.tokens.empty() && l.tokens[0].front() != '#') lines.push_back(std::move(l));
    if (end == text.size()) break;
  }
  return lines;
}

bool parse_double(std::string_view s, double& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && p == s.data() + s.size() && std::isfinite(out);
}

bool parse_int64(std::string_view s, long long& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && p == s.data() + s.size();
}

}  // namespace

FapFile parse_fap(std::string_view text, const std::string& source) {
  const auto lines = split_lines(text);
  auto fail = [&](int line, const std::string& what) -> Error {
    return Error(source + ":" + std::to_string(line) + ": " + what);
  };
  if (lines.empty()) throw Error(source + ": empty .fap file (expected the header 'version name fps frames')");
  const TextLine& h = lines[0];
  if (h.tokens.size() != 4)
    throw fail(h.number, "header must be 'version name fps frames' (4 tokens), got " + std::to_string(h.tokens.size()));
  FapFile f;
  double version = 0;
  if (!parse_double(h.tokens[0], version)) throw fail(h.number, "header version '" + std::string(h.tokens[0]) + "' is not a number");
  f.version = std::string(h.tokens[0]);
  f.name = std::string(h.tokens[1]);
  if (!parse_double(h.tokens[2], f.fps) || !(f.fps > 0))
    throw fail(h.number, "header fps '" + std::string(h.tokens[2]) + "' is not a positive number");
  long long n_frames = 0;
  if (!parse_int64(h.tokens[3], n_frames) || n_frames < 0)
    throw fail(h.number, "header frame count '" + std::string(h.tokens[3]) + "' is not a non-negative integer");

  size_t li = 1;
  int mask_entries = 0;
  for (long long frame = 0; frame < n_frames; ++frame) {
    if (li >= lines.size())
      throw Error(source + ": file ends after " + std::to_string(frame) + " frames; the header declares " + std::to_string(n_frames));
    const TextLine& m = lines[li++];
    const size_t entries = m.tokens.size();
    if (entries != 68 && entries != 69)
      throw fail(m.number, "frame " + std::to_string(frame) + " mask has " + std::to_string(entries) + " entries; expected 68 (or Greta's 69)");
    if (mask_entries == 0) mask_entries = static_cast<int>(entries);
    if (static_cast<int>(entries) != mask_entries)
      throw fail(m.number, "frame " + std::to_string(frame) + " mask has " + std::to_string(entries) + " entries, earlier frames " + std::to_string(mask_entries));
    const bool greta = entries == 69;
    FapFileFrame fr;
    size_t expected_values = 0;
    for (size_t k = 0; k < entries; ++k) {
      if (m.tokens[k] != "0" && m.tokens[k] != "1")
        throw fail(m.number, "mask entry " + std::to_string(k + 1) + " is '" + std::string(m.tokens[k]) + "'; expected 0 or 1");
      if (m.tokens[k] == "1") {
        if (k < 68) fr.mask.set(k);
        expected_values += greta ? 1 : (k == 0 ? 4 : (k == 1 ? 6 : 1));
      }
    }
    if (li >= lines.size()) throw fail(m.number, "frame " + std::to_string(frame) + " has a mask but no value line");
    const TextLine& v = lines[li++];
    long long index = -1;
    if (!parse_int64(v.tokens[0], index))
      throw fail(v.number, "value line must start with the frame index, got '" + std::string(v.tokens[0]) + "'");
    if (index != frame)
      throw fail(v.number, "frame index " + std::to_string(index) + " where " + std::to_string(frame) +
                               " was expected (indices must run 0..N-1 in order)");
    if (v.tokens.size() - 1 != expected_values)
      throw fail(v.number, "frame " + std::to_string(frame) + " has " + std::to_string(v.tokens.size() - 1) +
                               " values; its mask asks for " + std::to_string(expected_values));
    size_t t = 1;
    for (size_t k = 0; k < entries; ++k) {
      if (m.tokens[k] != "1") continue;
      const size_t count = greta ? 1 : (k == 0 ? 4 : (k == 1 ? 6 : 1));
      for (size_t c = 0; c < count; ++c, ++t) {
        double x = 0;
        if (!parse_double(v.tokens[t], x))
          throw fail(v.number, "value " + std::to_string(t) + " (FAP " + std::to_string(k + 1) + ") '" + std::string(v.tokens[t]) + "' is not a number");
        if (k == 0) {
          fr.viseme.push_back(x);
        } else if (k == 1) {
          fr.expression.push_back(x);
        } else if (k < 68) {
          fr.value[k] = x;
        }
      }
    }
    f.frames.push_back(std::move(fr));
  }
  if (li < lines.size())
    throw fail(lines[li].number, "content after the " + std::to_string(n_frames) + " frames the header declares");
  f.mask_entries = mask_entries == 0 ? 68 : mask_entries;
  return f;
}

FapFile read_fap_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open .fap file " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_fap(ss.str(), path.string());
}

void write_fap_file(const std::filesystem::path& path, const FapFile& file) { write_file_atomic(path, format_fap(file)); }

std::filesystem::path timecode_sidecar_path(const std::filesystem::path& fap_path) {
  return std::filesystem::path(fap_path.string() + ".timecode.csv");
}

FapRecorder::FapRecorder(std::string name) : name_(std::move(name)) {}

void FapRecorder::add(const FapFrame& frame) { frames_.push_back(frame); }

FapFile FapRecorder::to_fap_file() const {
  FapFile f;
  f.name = name_;
  f.fps = frames_.empty() ? 25.0 : frames_.front().timecode.rate.fps();
  for (const FapFrame& fr : frames_) {
    FapFileFrame out;
    out.mask = fr.mask;
    out.mask.reset(0);
    out.mask.reset(1);
    for (int n = 0; n < mpeg4::kFapCount; ++n)
      if (out.mask.test(static_cast<size_t>(n))) out.value[static_cast<size_t>(n)] = fr.fap[static_cast<size_t>(n)];
    f.frames.push_back(std::move(out));
  }
  return f;
}

std::string FapRecorder::sidecar_text() const {
  std::string s = "frame,timecode,rate,source_timestamp_ns,source_sequence,latency_frames,tracked,confidence\n";
  for (size_t i = 0; i < frames_.size(); ++i) {
    const FapFrame& f = frames_[i];
    char conf[32];
    std::snprintf(conf, sizeof conf, "%.4f", static_cast<double>(f.confidence));
    s += std::to_string(i) + "," + f.timecode.to_string() + "," + f.timecode.rate.to_string() + "," +
         std::to_string(f.source_timestamp_ns) + "," + std::to_string(f.source_sequence) + "," +
         std::to_string(f.latency_frames) + "," + (f.tracked ? "1" : "0") + "," + conf + "\n";
  }
  return s;
}

void FapRecorder::save(const std::filesystem::path& fap_path) const {
  if (frames_.empty()) throw Error("no FAP frames to write to " + fap_path.string());
  write_file_atomic(fap_path, format_fap(to_fap_file()));
  write_file_atomic(timecode_sidecar_path(fap_path), sidecar_text());
}

}  // namespace faceover::anim
