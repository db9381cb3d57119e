// The faceover plugin's parameter table (static, published through the ABI) and the
// typed settings an instance holds. Parameter names are stable identifiers: never
// rename or reuse one (docs/abi.md).
#pragma once

#include <cstdint>
#include <string>

#include <vsp/vsp_plugin.h>

namespace faceover::plugin {

enum class ParamId : uint32_t {
  Camera = 0,       // indices into the table, in table order
  CameraSync,
  CameraColourspace,
  Profile,
  LayerMode,
  OverlayOpacity,
  OscTarget,
  FapFile,
  Blink,
  IdleNoise,
  LossHold,
  Count
};

/// The table itself: kParamCount entries with static storage.
const VspParamInfo* param_table();
inline constexpr uint32_t kParamCount = static_cast<uint32_t>(ParamId::Count);

/// Every parameter's current value, typed. Defaults come from the table.
struct Settings {
  std::string camera;          // capture spec ("" = no camera)
  std::string camera_sync;     // "live" | "lockstep"
  std::string camera_colourspace;  // OCIO space of the camera's 8-bit video
  std::string profile;         // actor profile JSON path ("" = calibrate on first frame)
  std::string layer_mode;      // "transparent" | "feedback"
  double overlay_opacity = 1;  // 0..1, feedback layer alpha
  std::string osc_target;      // "" | host:port
  std::string fap_file;        // "" | path of the .fap written when the instance closes
  bool blink = true;
  double idle_noise = 1;       // 0..2, scale of the idle motion
  double loss_hold_s = 0.5;    // seconds the last pose is held after losing track

  static Settings defaults();
};

/// Validates `value` against the table entry `index` and stores it in `s`.
/// Returns VSP_OK, VSP_ERR_INVALID_ARG (bad index/type/struct) or VSP_ERR_OUT_OF_RANGE,
/// with `error` saying why in words.
VspResult apply_param(Settings& s, uint32_t index, const VspParamValue& value, std::string& error);

}  // namespace faceover::plugin
