#include "params.h"

#include <cmath>

namespace faceover::plugin {
namespace {

constexpr uint32_t kSize = sizeof(VspParamInfo);

// clang-format off
const VspParamInfo kParams[kParamCount] = {
  {kSize, VSP_PARAM_STRING, "camera", "Face camera",
   "Capture spec: gige:<id>, v4l2:/dev/videoN or file:<path>[?options]; empty = no camera.",
   0, 0, 0, "", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_STRING, "camera_sync", "Camera sync",
   "live: capture and tracking on their own threads, the newest frame wins; "
   "lockstep: one file frame per tick, deterministic (offline, tests).",
   0, 0, 0, "live", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_STRING, "camera_colourspace", "Camera colour space",
   "OCIO colour space of the face camera's 8-bit video in the host's config (for the feedback layer).",
   0, 0, 0, "srgb_texture", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_STRING, "profile", "Actor profile",
   "Path of the actor profile JSON (eye templates, neutral head, thresholds); "
   "empty = calibrate on the first tracked frame.",
   0, 0, 0, "", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_STRING, "layer_mode", "Layer",
   "avatar: the animated avatar head; avatar+feedback: the avatar with the tracker's inset beside it "
   "(rehearsal); feedback: the tracker's feedback display (paper Fig. 8) only; transparent: no pixels.",
   0, 0, 0, "avatar", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "overlay_opacity", "Feedback opacity",
   "Alpha of the feedback layer, 0..1.", 0, 1, 1, "", 0, 0},
  {kSize, VSP_PARAM_STRING, "osc_target", "OSC target",
   "host:port to stream FAPs, AUs and head pose over OSC (liblo); empty = off.",
   0, 0, 0, "", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_STRING, "fap_file", "FAP file",
   "Path of an MPEG-4 .fap file (plus .timecode.csv sidecar) written when the instance closes; empty = off.",
   0, 0, 0, "", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_BOOL, "blink", "Blinking",
   "Time-based blinking (secondary behaviour).", 0, 1, 1, "", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_DOUBLE, "idle_noise", "Idle motion",
   "Scale of the Perlin-noise idle motion on head and brows, 0..2 (1 = designed amount).",
   0, 2, 1, "", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_DOUBLE, "loss_hold_s", "Hold on loss",
   "Seconds the last pose is held after tracking is lost before easing into idle, 0..10.",
   0, 10, 0.5, "", VSP_PARAM_FLAG_RESTART, 0},
  {kSize, VSP_PARAM_STRING, "avatar", "Avatar package",
   "Folder of an avatar package from faceover-avatar build; empty = the embedded generic head. "
   "A missing or damaged package is refused and the current avatar kept.",
   0, 0, 0, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "head_x", "Head position x",
   "Where the head's centre sits across the output frame, 0 = left edge, 1 = right edge.", -0.5, 1.5, 0.5, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "head_y", "Head position y",
   "Where the head's centre sits down the output frame, 0 = top edge, 1 = bottom edge.", -0.5, 1.5, 0.45, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "head_height", "Head size",
   "Chin-to-crown height of the head as a fraction of the frame height, 0.02..2.", 0.02, 2, 0.4, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "head_yaw_deg", "Extra yaw",
   "Degrees added to the tracked head yaw (positive turns to the face's left), -90..90.", -90, 90, 0, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "head_pitch_deg", "Extra pitch",
   "Degrees added to the tracked head pitch (positive pitches down), -90..90.", -90, 90, 0, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "head_roll_deg", "Extra roll",
   "Degrees added to the tracked head roll (positive rolls to the face's right), -180..180.", -180, 180, 0, "", 0, 0},
  {kSize, VSP_PARAM_BOOL, "follow", "Follow the actor",
   "Move the head with the actor's tracked head position in the face camera, the neutral position as origin.",
   0, 1, 0, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "follow_gain", "Follow gain",
   "Avatar eye separations moved per eye separation the actor moves in the face camera, 0..4.", 0, 4, 1, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "key_intensity", "Key light",
   "Intensity of the key light (linear, 1 = a white diffuse surface facing it renders at its albedo), 0..10.",
   0, 10, 0.8, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "key_azimuth_deg", "Key azimuth",
   "Direction the key light comes from, degrees round from the camera towards the frame's left (-180..180).",
   -180, 180, 34, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "key_elevation_deg", "Key elevation",
   "Height of the key light above the camera's horizon, degrees (-90..90).", -90, 90, 27, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "fill_intensity", "Fill light",
   "Intensity of the fill light, from the opposite side to the key and lower, 0..10.", 0, 10, 0.27, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "ambient", "Ambient light",
   "Intensity of the uniform ambient light, 0..10.", 0, 10, 0.15, "", 0, 0},
  {kSize, VSP_PARAM_DOUBLE, "key_gain", "Key gain",
   "The avatar's alpha is its antialiased coverage times this gain, 0..1 (premultiplied: colour scales with it).",
   0, 1, 1, "", 0, 0},
  {kSize, VSP_PARAM_INT, "antialias", "Antialiasing",
   "Antialiasing of the avatar's silhouette: n x n GL multisamples per pixel (capped at the driver's "
   "maximum, 4 on llvmpipe), 1 (off)..4.", 1, 4, 2, "", 0, 0},
  {kSize, VSP_PARAM_STRING, "weights", "Puppetry weights",
   "How skin vertices follow the FDPs: smooth (barycentric weights diffused along the mesh, no creases) or "
   "barycentric (the paper's §3.2.5, three FDPs per vertex).",
   0, 0, 0, "smooth", 0, 0},
};
// clang-format on

bool one_of(const std::string& v, std::initializer_list<const char*> allowed, std::string& error,
            const char* name) {
  for (const char* a : allowed)
    if (v == a) return true;
  error = std::string("parameter '") + name + "': '" + v + "' is not one of";
  for (const char* a : allowed) error += std::string(" '") + a + "'";
  return false;
}

const VspParamInfo& at(ParamId id) { return kParams[static_cast<uint32_t>(id)]; }

}  // namespace

const VspParamInfo* param_table() { return kParams; }

Settings Settings::defaults() {
  Settings s;
  s.camera = at(ParamId::Camera).default_string;
  s.camera_sync = at(ParamId::CameraSync).default_string;
  s.camera_colourspace = at(ParamId::CameraColourspace).default_string;
  s.profile = at(ParamId::Profile).default_string;
  s.layer_mode = at(ParamId::LayerMode).default_string;
  s.overlay_opacity = at(ParamId::OverlayOpacity).default_value;
  s.osc_target = at(ParamId::OscTarget).default_string;
  s.fap_file = at(ParamId::FapFile).default_string;
  s.blink = at(ParamId::Blink).default_value != 0;
  s.idle_noise = at(ParamId::IdleNoise).default_value;
  s.loss_hold_s = at(ParamId::LossHold).default_value;
  s.avatar = at(ParamId::Avatar).default_string;
  s.head_x = at(ParamId::HeadX).default_value;
  s.head_y = at(ParamId::HeadY).default_value;
  s.head_height = at(ParamId::HeadHeight).default_value;
  s.head_yaw_deg = at(ParamId::HeadYaw).default_value;
  s.head_pitch_deg = at(ParamId::HeadPitch).default_value;
  s.head_roll_deg = at(ParamId::HeadRoll).default_value;
  s.follow = at(ParamId::Follow).default_value != 0;
  s.follow_gain = at(ParamId::FollowGain).default_value;
  s.key_intensity = at(ParamId::KeyIntensity).default_value;
  s.key_azimuth_deg = at(ParamId::KeyAzimuth).default_value;
  s.key_elevation_deg = at(ParamId::KeyElevation).default_value;
  s.fill_intensity = at(ParamId::FillIntensity).default_value;
  s.ambient = at(ParamId::Ambient).default_value;
  s.key_gain = at(ParamId::KeyGain).default_value;
  s.antialias = static_cast<int64_t>(at(ParamId::Antialias).default_value);
  s.weights = at(ParamId::Weights).default_string;
  return s;
}

VspResult apply_param(Settings& s, uint32_t index, const VspParamValue& value, std::string& error) {
  if (index >= kParamCount) {
    error = "parameter index " + std::to_string(index) + " is out of range (the table has " +
            std::to_string(kParamCount) + ")";
    return VSP_ERR_INVALID_ARG;
  }
  const VspParamInfo& info = kParams[index];
  if (value.struct_size < offsetof(VspParamValue, s) + sizeof(value.s)) {
    error = std::string("parameter '") + info.name + "': VspParamValue.struct_size too small";
    return VSP_ERR_INVALID_ARG;
  }
  if (value.type != info.type) {
    error = std::string("parameter '") + info.name + "': wrong value type";
    return VSP_ERR_INVALID_ARG;
  }
  double number = 0;
  std::string text;
  switch (info.type) {
    case VSP_PARAM_BOOL:
      if (value.i != 0 && value.i != 1) {
        error = std::string("parameter '") + info.name + "': a bool is 0 or 1";
        return VSP_ERR_OUT_OF_RANGE;
      }
      number = static_cast<double>(value.i);
      break;
    case VSP_PARAM_INT: number = static_cast<double>(value.i); break;
    case VSP_PARAM_DOUBLE: number = value.d; break;
    case VSP_PARAM_STRING:
      if (!value.s) {
        error = std::string("parameter '") + info.name + "': NULL string";
        return VSP_ERR_INVALID_ARG;
      }
      text = value.s;
      break;
    default: return VSP_ERR_INVALID_ARG;
  }
  if (info.type != VSP_PARAM_STRING && (!std::isfinite(number) || number < info.min_value || number > info.max_value)) {
    error = std::string("parameter '") + info.name + "': " + std::to_string(number) + " is outside " +
            std::to_string(info.min_value) + ".." + std::to_string(info.max_value);
    return VSP_ERR_OUT_OF_RANGE;
  }
  switch (static_cast<ParamId>(index)) {
    case ParamId::Camera: s.camera = text; break;
    case ParamId::CameraSync:
      if (!one_of(text, {"live", "lockstep"}, error, info.name)) return VSP_ERR_OUT_OF_RANGE;
      s.camera_sync = text;
      break;
    case ParamId::CameraColourspace: s.camera_colourspace = text; break;
    case ParamId::Profile: s.profile = text; break;
    case ParamId::LayerMode:
      if (!one_of(text, {"avatar", "avatar+feedback", "feedback", "transparent"}, error, info.name))
        return VSP_ERR_OUT_OF_RANGE;
      s.layer_mode = text;
      break;
    case ParamId::OverlayOpacity: s.overlay_opacity = number; break;
    case ParamId::OscTarget: s.osc_target = text; break;
    case ParamId::FapFile: s.fap_file = text; break;
    case ParamId::Blink: s.blink = number != 0; break;
    case ParamId::IdleNoise: s.idle_noise = number; break;
    case ParamId::LossHold: s.loss_hold_s = number; break;
    case ParamId::Avatar: s.avatar = text; break;
    case ParamId::HeadX: s.head_x = number; break;
    case ParamId::HeadY: s.head_y = number; break;
    case ParamId::HeadHeight: s.head_height = number; break;
    case ParamId::HeadYaw: s.head_yaw_deg = number; break;
    case ParamId::HeadPitch: s.head_pitch_deg = number; break;
    case ParamId::HeadRoll: s.head_roll_deg = number; break;
    case ParamId::Follow: s.follow = number != 0; break;
    case ParamId::FollowGain: s.follow_gain = number; break;
    case ParamId::KeyIntensity: s.key_intensity = number; break;
    case ParamId::KeyAzimuth: s.key_azimuth_deg = number; break;
    case ParamId::KeyElevation: s.key_elevation_deg = number; break;
    case ParamId::FillIntensity: s.fill_intensity = number; break;
    case ParamId::Ambient: s.ambient = number; break;
    case ParamId::KeyGain: s.key_gain = number; break;
    case ParamId::Antialias: s.antialias = static_cast<int64_t>(number); break;
    case ParamId::Weights:
      if (!one_of(text, {"smooth", "barycentric"}, error, info.name)) return VSP_ERR_OUT_OF_RANGE;
      s.weights = text;
      break;
    case ParamId::Count: break;
  }
  return VSP_OK;
}

}  // namespace faceover::plugin
