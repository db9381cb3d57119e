#include "faceover/host/options.h"

#include <charconv>

#include "faceover/host/exr_output.h"
#include "faceover/support/error.h"

namespace faceover::host {
namespace {

template <typename T>
T parse_number(const std::string& flag, const std::string& text, T min_value, T max_value) {
  T v{};
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || v < min_value || v > max_value) {
    throw Error(flag + " '" + text + "': expected an integer in [" + std::to_string(min_value) + ", " +
                std::to_string(max_value) + "]");
  }
  return v;
}

LogLevel parse_level(const std::string& text) {
  if (text == "error") return LogLevel::error;
  if (text == "warning") return LogLevel::warning;
  if (text == "info") return LogLevel::info;
  if (text == "debug") return LogLevel::debug;
  throw Error("--log-level '" + text + "': expected error, warning, info or debug");
}

}  // namespace

std::string vshost_usage() {
  return R"(usage: vshost --plugin PATH [--param NAME=VALUE ...] [--plugin PATH ...] [options]

Runs a VSP plugin on a clock, composites its layer over a background plate in
scene-linear light and writes EXR frames, a JSON-lines face sidecar and a preview.

plugin
  --plugin PATH|NAME        the plugin: a path (with a '/'), or a name searched on
                            $VSP_PLUGIN_PATH then the installed lib/vsp-plugins (never
                            the current directory); repeat it for several layers,
                            composited in order (first lowest)
  --list-params             print each plugin's parameter table and exit
  --param NAME=VALUE        set a parameter of the --plugin before it, before the
                            first tick (repeatable)
clock
  --fps RATE                24, 25, 30, 50, 60, 23.976, 29.97, 29.97df, 59.94, 59.94df,
                            or NUM/DEN[df] (default 25)
  --timecode HH:MM:SS:FF    start time address (';' before FF for drop-frame;
                            default 00:00:00:00)
  --frames N                ticks to run (default: one second)
  --realtime                pace ticks on CLOCK_MONOTONIC (default: as fast as possible)
  --allow-no-layer          exit 0 even when every tick's process() failed (default: exit 1)
picture
  --plate PATH              still image, image sequence (name_%04d.png), video or EXR
                            (default: a generated neutral studio gradient)
  --plate-colourspace NAME  the plate's OCIO colour space (default: srgb_texture,
                            lin_rec709 for EXR)
  --plate-delay N|auto      delay the plate by N frames (auto: the plugin's declared
                            latency), so a latent face layer lines up with its video
                            (default 0)
  --width PX --height PX    output size (default: the plate's size, else 1280x720)
  --pixel-aspect N[/D]      the output's pixel aspect ratio, told to the plugin
                            (default 1/1: square pixels)
  --layer-format F          float (RGBA32F, default) or half (RGBA16F; offered only
                            to plugins of VSP ABI 1.1 or later)
colour
  --ocio-config PATH        OCIO config (default: $OCIO, else faceover://default)
  --working-space NAME      scene-linear blending space (default: the scene_linear role)
  --display NAME            OCIO display for the preview (default: the config's first)
  --view NAME               OCIO view (default: the display's first)
output
  --out DIR                 write DIR/frame_%06d.exr and DIR/faces.jsonl
  --exr-compression C       none, rle, zips, zip (default), piz (lossless), or dwaa,
                            dwab (LOSSY, DCT-based; a warning says so)
  --sidecar FILE            write the per-tick JSON lines to FILE (with or without
                            --out; layer k >= 2 to FILE's stem + _layer<k>)
  --tick-log FILE           a CSV line per tick, written at the end: how late the
                            tick started, process() and the tick thread's own time,
                            whether its output frame was dropped (for profiling)
  --no-composite            record only the layers (fill + key), no composite: for
                            hosts that composite downstream
  --preview FILE            write an 8-bit display-referred preview video (.mp4, .avi)
  --png DIR                 write DIR/frame_%06d.png, 8-bit through the display/view
  --log-level LEVEL         error, warning, info (default) or debug
  --help, --version

exit status: 0 success, 1 runtime failure, 2 usage error
)";
}

HostOptions parse_host_options(const std::vector<std::string>& args) {
  HostOptions o;
  std::optional<std::string> timecode_text;
  std::optional<uint64_t> frames;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& flag = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw Error(flag + ": missing value");
      return args[++i];
    };
    if (flag == "--help" || flag == "-h") {
      o.help = true;
    } else if (flag == "--version") {
      o.version = true;
    } else if (flag == "--plugin") {
      const std::string path = value();
      if (!o.plugins.empty() && o.plugins.back().path.empty()) {
        o.plugins.back().path = path;  // --params came first: they belong to this one
      } else {
        o.plugins.push_back({path, {}});
      }
    } else if (flag == "--list-params") {
      o.list_params = true;
    } else if (flag == "--param") {
      if (o.plugins.empty()) o.plugins.push_back({});
      o.plugins.back().params.push_back(value());
    } else if (flag == "--fps") {
      const std::string v = value();
      try {
        o.rate = FrameRate::parse(v);
      } catch (const Error& e) {
        throw Error("--fps '" + v + "': " + e.what());
      }
    } else if (flag == "--timecode") {
      timecode_text = value();
    } else if (flag == "--frames") {
      frames = parse_number<uint64_t>(flag, value(), 1, 1'000'000'000ull);
    } else if (flag == "--realtime") {
      o.realtime = true;
    } else if (flag == "--allow-no-layer") {
      o.allow_no_layer = true;
    } else if (flag == "--plate") {
      o.plate = value();
    } else if (flag == "--plate-colourspace") {
      o.plate_colourspace = value();
    } else if (flag == "--plate-delay") {
      const std::string v = value();
      if (v == "auto") {
        o.plate_delay_auto = true;
      } else {
        o.plate_delay_auto = false;
        o.plate_delay_frames = parse_number<uint32_t>(flag, v, 0, 1000);
      }
    } else if (flag == "--width") {
      o.width_px = parse_number<int>(flag, value(), 1, 16384);
    } else if (flag == "--height") {
      o.height_px = parse_number<int>(flag, value(), 1, 16384);
    } else if (flag == "--pixel-aspect") {
      const std::string v = value();
      const size_t slash = v.find('/');
      o.pixel_aspect_num = parse_number<uint32_t>(flag, v.substr(0, slash), 1, 1000000);
      o.pixel_aspect_den = slash == std::string::npos ? 1u : parse_number<uint32_t>(flag, v.substr(slash + 1), 1, 1000000);
    } else if (flag == "--layer-format") {
      const std::string v = value();
      try {
        o.layer_format = parse_layer_format(v);
      } catch (const Error& e) {
        throw Error("--layer-format: " + std::string(e.what()));
      }
    } else if (flag == "--ocio-config") {
      o.ocio_config = value();
    } else if (flag == "--working-space") {
      o.working_space = value();
    } else if (flag == "--display") {
      o.display = value();
    } else if (flag == "--view") {
      o.view = value();
    } else if (flag == "--out") {
      o.out_dir = value();

    } else if (flag == "--exr-compression") {
      o.exr_compression = value();
      try {
        (void)parse_exr_compression(o.exr_compression);
      } catch (const Error& e) {
        throw Error("--exr-compression: " + std::string(e.what()));
      }
    } else if (flag == "--sidecar") {
      o.sidecar_path = value();
    } else if (flag == "--tick-log") {
      o.tick_log_path = value();
    } else if (flag == "--no-composite") {
      o.no_composite = true;
    } else if (flag == "--png") {
      o.png_dir = value();
    } else if (flag == "--preview") {
      o.preview_path = value();
    } else if (flag == "--log-level") {
      o.log_level = parse_level(value());
    } else {
      throw Error("unknown option '" + flag + "' (see vshost --help)");
    }
  }
  if (o.help || o.version) return o;
  if (o.plugins.empty() || o.plugins.front().path.empty()) throw Error("--plugin PATH is required (see vshost --help)");
  if (o.width_px.has_value() != o.height_px.has_value()) throw Error("--width and --height go together");
  o.start = Timecode{};
  o.start.rate = o.rate;
  if (timecode_text) {
    try {
      o.start = Timecode::parse(*timecode_text, o.rate);
    } catch (const Error& e) {
      throw Error("--timecode '" + *timecode_text + "' at " + o.rate.to_string() + " fps: " + e.what());
    }
  }
  o.frames = frames.value_or(o.rate.nominal_fps());
  return o;
}

}  // namespace faceover::host
