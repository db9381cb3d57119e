#include "faceover/capture/spec.h"

#include <charconv>
#include <cmath>
#include <set>
#include <sstream>

#include "faceover/support/error.h"

namespace faceover::capture {
namespace {

[[noreturn]] void fail(std::string_view spec, const std::string& what) {
  throw Error("capture spec '" + std::string(spec) + "': " + what);
}

int parse_size(std::string_view spec, std::string_view key, std::string_view value) {
  int result = 0;
  const auto* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, result);
  if (ec != std::errc() || ptr != end || result <= 0 || result > 65535)
    fail(spec, "option '" + std::string(key) + "' wants a whole number of pixels in 1..65535, got '" +
                   std::string(value) + "'");
  return result;
}

double parse_fps(std::string_view spec, std::string_view value) {
  // std::from_chars for double is in libstdc++ 11+, which Debian 12 has.
  double result = 0.0;
  const auto* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, result);
  if (ec != std::errc() || ptr != end || !std::isfinite(result) || result <= 0.0 || result > 10000.0)
    fail(spec, "option 'fps' wants a frame rate in (0, 10000], got '" + std::string(value) + "'");
  return result;
}

bool parse_bool(std::string_view spec, std::string_view key, std::string_view value) {
  if (value == "1" || value == "true" || value == "yes" || value == "on") return true;
  if (value == "0" || value == "false" || value == "no" || value == "off") return false;
  fail(spec, "option '" + std::string(key) + "' wants 0 or 1, got '" + std::string(value) + "'");
}

}  // namespace

SourceSpec SourceSpec::parse(std::string_view text) {
  SourceSpec spec;
  spec.text = std::string(text);
  if (text.empty()) fail(text, "empty; expected gige:<id>, v4l2:/dev/videoN or file:<path>");

  const auto colon = text.find(':');
  if (colon == std::string_view::npos)
    fail(text, "no kind; expected 'gige:', 'v4l2:' or 'file:' before the target");
  const std::string_view kind = text.substr(0, colon);
  if (kind == "gige") spec.kind = SourceKind::Gige;
  else if (kind == "v4l2") spec.kind = SourceKind::V4l2;
  else if (kind == "file") spec.kind = SourceKind::File;
  else fail(text, "unknown kind '" + std::string(kind) + "'; expected gige, v4l2 or file");

  std::string_view rest = text.substr(colon + 1);
  const auto question = rest.find('?');
  const std::string_view target = rest.substr(0, question);
  const std::string_view query =
      question == std::string_view::npos ? std::string_view{} : rest.substr(question + 1);
  spec.target = std::string(target);

  switch (spec.kind) {
    case SourceKind::Gige:
      break;  // empty = first camera found
    case SourceKind::V4l2:
      if (target.empty()) fail(text, "v4l2 needs a device path, e.g. v4l2:/dev/video0");
      if (target.front() != '/')
        fail(text, "v4l2 device '" + std::string(target) + "' is not an absolute path (/dev/videoN)");
      break;
    case SourceKind::File:
      if (target.empty()) fail(text, "file needs a path, e.g. file:clip.mp4");
      break;
  }

  if (question != std::string_view::npos && query.empty()) fail(text, "'?' with no options after it");
  std::set<std::string, std::less<>> seen;
  std::string_view remaining = query;
  while (!remaining.empty()) {
    const auto amp = remaining.find('&');
    const std::string_view item = remaining.substr(0, amp);
    remaining = amp == std::string_view::npos ? std::string_view{} : remaining.substr(amp + 1);
    if (item.empty()) fail(text, "empty option (stray '&')");
    const auto eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0)
      fail(text, "option '" + std::string(item) + "' is not key=value");
    const std::string_view key = item.substr(0, eq);
    const std::string_view value = item.substr(eq + 1);
    if (value.empty()) fail(text, "option '" + std::string(key) + "' has no value");
    if (!seen.emplace(key).second) fail(text, "option '" + std::string(key) + "' given twice");

    if (key == "width") {
      spec.settings.width_px = parse_size(text, key, value);
    } else if (key == "height") {
      spec.settings.height_px = parse_size(text, key, value);
    } else if (key == "fps") {
      spec.settings.fps = parse_fps(text, value);
    } else if (key == "format") {
      if (spec.kind == SourceKind::File)
        fail(text, "option 'format' does not apply to file sources (files decode to BGR)");
      const auto format = parse_pixel_format(value);
      if (!format)
        fail(text, "option 'format' has unknown pixel format '" + std::string(value) +
                       "' (known: Mono8, BayerRG8, BayerGB8, BayerGR8, BayerBG8, RGB8, BGR8, "
                       "YUV422_8_UYVY, YUV422_8, NV12, MJPEG)");
      spec.settings.format = format;
    } else if (key == "mode") {
      if (spec.kind != SourceKind::File) fail(text, "option 'mode' applies to file sources only");
      if (value == "lockstep") spec.mode = PlaybackMode::Lockstep;
      else if (value == "realtime") spec.mode = PlaybackMode::Realtime;
      else fail(text, "option 'mode' wants lockstep or realtime, got '" + std::string(value) + "'");
    } else if (key == "loop") {
      if (spec.kind != SourceKind::File) fail(text, "option 'loop' applies to file sources only");
      spec.loop = parse_bool(text, key, value);
    } else {
      fail(text, "unknown option '" + std::string(key) +
                     "' (known: width, height, fps, format, mode, loop)");
    }
  }
  if (spec.settings.width_px.has_value() != spec.settings.height_px.has_value())
    fail(text, "options 'width' and 'height' must be given together");
  return spec;
}

std::string SourceSpec::to_string() const {
  std::ostringstream out;
  switch (kind) {
    case SourceKind::Gige: out << "gige:"; break;
    case SourceKind::V4l2: out << "v4l2:"; break;
    case SourceKind::File: out << "file:"; break;
  }
  out << target;
  char sep = '?';
  auto add = [&](std::string_view key, const auto& value) {
    out << sep << key << '=' << value;
    sep = '&';
  };
  if (settings.width_px) add("width", *settings.width_px);
  if (settings.height_px) add("height", *settings.height_px);
  if (settings.fps) add("fps", *settings.fps);
  if (settings.format) add("format", pixel_format_name(*settings.format));
  if (kind == SourceKind::File && mode == PlaybackMode::Realtime) add("mode", "realtime");
  if (kind == SourceKind::File && loop) add("loop", 1);
  return out.str();
}

}  // namespace faceover::capture
