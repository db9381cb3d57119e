// faceover/tracker/profile.h — an actor's profile: what the tracker learns about one
// actor (eye templates, neutral head, skin model, detector thresholds), saved so a
// later session starts tracking at once instead of cold-starting.
//
// On disk: `<name>.json` (nlohmann_json) plus the templates as PNG files beside it,
// named in the JSON and after their content (`<stem>.left_eye.<hash>.png`, likewise
// `right_eye` and `nose`). Every file is written atomically (faceover/support/
// atomic_file.h); the PNGs first, the JSON last, so a reader never sees a JSON that
// names missing templates, and a save that fails part-way leaves the previous profile
// loading whole (new images never replace the ones its JSON names). Images no JSON of
// this stem names any more are removed after the JSON is written.
// Errors: load() and save() throw faceover::Error naming the file and the field.
//
// Versions: `version` is the profile format this tracker writes (kProfileVersion, 3).
// Version 2 (before the mouth AU thresholds were stored) still loads: it has no
// `mouth_aus` and the tracker's configured AU16/AU20 thresholds apply, and it is saved
// again as version 3. Any other version is refused with the reason (version 1 had no
// nose template or mouth calibration: calibrate the actor again); so is a profile whose
// format, fields or images are damaged. Keys this tracker does not own (e.g. the operator application's
// per-AU overrides) are kept as they were and written back by save().
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "faceover/tracker/eyes.h"
#include "faceover/tracker/pose.h"
#include "faceover/tracker/skin.h"

namespace faceover::tracker {

/// The wrinkle detectors, in this order: AU2 forehead, AU4 brow, AU9 nose,
/// AU12 and AU6 crow's-feet (see tracker.h).
inline constexpr std::size_t kWrinkleDetectorCount = 5;
/// The index of AU12's crow's-feet detector in that order. With tracker.h's default
/// Au12Source::LipCorners AU12 is read from `ActorProfile::lip_corners` instead, and this
/// detector only keeps the paper's reading for `au12=crows`.
inline constexpr std::size_t kAu12CrowsFeetDetector = 3;

struct DetectorState {
  double threshold = 0;  ///< t(n) at save time
  double c = 0;          ///< the paper's constant c for this detector
};

/// The profile format version this tracker writes (it also reads kOldestProfileVersion).
inline constexpr int kProfileVersion = 3;
inline constexpr int kOldestProfileVersion = 2;

/// Per-actor mouth calibration (issue 12), from the neutral frame: the mouth height seen
/// with the mouth closed and the AU26 thresholds derived from it (hysteresis: the state
/// turns on at `open_height`, off below `close_height`). Heights in eye separations.
struct MouthCalibration {
  double neutral_height = 0;
  double open_height = 0;
  double close_height = 0;
  bool valid() const { return open_height > 0 && close_height > 0 && close_height <= open_height; }
};

/// The mouth's AU16 and AU20 thresholds for this actor (TrackerConfig::mouth's fields of
/// the same names, in eye separations), so an operator's edit travels with the actor.
/// AU26's are MouthCalibration's open/close heights.
struct MouthAuThresholds {
  double stretch_width = 0;      ///< AU20 lip stretcher: on at width >= this
  double pucker_max_width = 0;   ///< AU16 lip pucker: an opening narrower than this,
  double pucker_min_height = 0;  ///<   at least this tall,
  double pucker_min_aspect = 0;  ///<   with height / width >= this
  bool valid() const {
    return stretch_width > 0 && pucker_max_width > 0 && pucker_min_height > 0 && pucker_min_aspect > 0;
  }
};

/// Per-actor AU12 calibration (issue 12, tracker.h Au12Source::LipCorners): the mouth
/// corners' distance on the neutral frame and the adaptive detector's state (wrinkles.h:
/// the threshold in force at save time and its constant c), in eye separations. Optional
/// in the file (key `lip_corners`, written since issue 12 session 11); without it the
/// tracker calibrates on the first frame whose corners it reads.
struct LipCornerCalibration {
  double neutral_width = 0;
  double threshold = 0;
  double c = 0;
  bool valid() const { return neutral_width > 0 && threshold > 0 && c > 0; }
};

struct ActorProfile {
  EyeTemplates templates;
  NeutralHead neutral;
  SkinModel skin;
  std::array<DetectorState, kWrinkleDetectorCount> detectors{};
  bool has_detectors = false;
  cv::Mat nose_template;            ///< CV_8UC1, the point pose's nose (tracker.h), may be empty
  PointPoseNeutral point_neutral;   ///< the neutral frame's eyes and nose for the point pose
  MouthCalibration mouth;
  /// Empty for a version-2 profile (the tracker's configuration then applies).
  std::optional<MouthAuThresholds> mouth_aus;
  std::optional<LipCornerCalibration> lip_corners;
  /// Top-level keys of the file this tracker does not own, as a JSON object's text
  /// ("{}" or empty when none); save() writes them back unchanged.
  std::string unknown_keys_json;

  /// The bytes of the file at a path, or nullopt when it cannot be read.
  using ReadFile = std::function<std::optional<std::string>(const std::filesystem::path&)>;
  /// Reads `path` and the PNGs it names (relative to its folder).
  static ActorProfile load(const std::filesystem::path& path);
  /// load() without the disk: `text` is the JSON of a profile at `path` (which names it
  /// in errors and is the folder its PNGs are relative to), and `read_file` gives those
  /// PNGs' bytes. load() is this with the file's text and a disk reader; the fuzz target
  /// (tests/fuzz/profile_fuzz.cpp) gives it bytes from memory.
  static ActorProfile parse(std::string_view text, const std::filesystem::path& path, const ReadFile& read_file);
  /// Writes `path` and the two PNGs beside it.
  void save(const std::filesystem::path& path) const;
};

}  // namespace faceover::tracker
