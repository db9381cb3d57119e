// faceover/host/options.h — vshost's command line.
//
// The flags are listed in vshost_usage() and documented in docs/vshost.md. Parsing
// checks the syntax and form of every value (rates, timecodes, counts, sizes)
// without touching files, so a usage error is reported before anything loads.
// Errors: faceover::Error naming the flag and the value at fault.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "faceover/host/layer.h"
#include "faceover/host/logger.h"
#include "faceover/support/timecode.h"

namespace faceover::host {

/// One `--plugin PATH` and the `--param`s that follow it (before the next --plugin).
struct PluginLayerOptions {
  std::string path;                 ///< a file path, or a bare name searched on VSP_PLUGIN_PATH
  std::vector<std::string> params;  ///< name=value, in order
};

struct HostOptions {
  bool help = false;
  bool version = false;
  /// --plugin, repeatable (at least one unless --help/--version): the layers, composited
  /// over the plate in this order (the first lowest). A --param belongs to the --plugin
  /// before it; --params given before any --plugin belong to the first.
  std::vector<PluginLayerOptions> plugins;
  bool list_params = false;                  ///< --list-params
  FrameRate rate;                            ///< --fps (default 25)
  Timecode start;                            ///< --timecode (default 00:00:00:00)
  uint64_t frames = 0;                       ///< --frames (default: one second of ticks)
  bool realtime = false;                     ///< --realtime
  bool allow_no_layer = false;               ///< --allow-no-layer: a run without any layer still exits 0
  std::optional<std::string> plate;          ///< --plate
  std::optional<std::string> plate_colourspace;  ///< --plate-colourspace
  /// --plate-delay N|auto: hold the plate's first frame N ticks so plate frame t - N lies
  /// under the layer of tick t; auto = the plugin's declared latency_frames (0 = off).
  uint32_t plate_delay_frames = 0;
  bool plate_delay_auto = false;
  std::optional<int> width_px, height_px;    ///< --width / --height
  /// --pixel-aspect NUM/DEN (or NUM): the output's pixel aspect, told to the plugin (ABI
  /// 1.1) and written as the EXR pixelAspectRatio; 1/1 by default.
  uint32_t pixel_aspect_num = 1, pixel_aspect_den = 1;
  /// --layer-format half|float: the layer format offered to the plugin (half only to a
  /// plugin of ABI minor >= 1; a 1.0 plugin gets float).
  LayerFormat layer_format = LayerFormat::rgba32f;
  std::optional<std::string> ocio_config;    ///< --ocio-config (else $OCIO, else default)
  std::optional<std::string> working_space;  ///< --working-space (else the scene_linear role)
  std::optional<std::string> display, view;  ///< --display / --view (else the config's defaults)
  std::optional<std::string> out_dir;        ///< --out
  std::optional<std::string> preview_path;   ///< --preview
  std::optional<std::string> png_dir;        ///< --png: display-referred PNG per frame
  std::optional<std::string> tick_log_path;  ///< --tick-log FILE: per-tick timing CSV, written at the end
  std::optional<std::string> sidecar_path;   ///< --sidecar FILE: the JSON lines there (with or without --out)
  bool no_composite = false;                 ///< --no-composite: layer parts only (fill + key)
  std::string exr_compression = "zip";       ///< --exr-compression (checked by parse_exr_compression)
  LogLevel log_level = LogLevel::info;       ///< --log-level
};

/// The --help text.
std::string vshost_usage();

/// Parses argv[1..]; throws faceover::Error (a usage error) naming the flag.
HostOptions parse_host_options(const std::vector<std::string>& args);

}  // namespace faceover::host
