// faceover/tracker/profile.h — an actor's profile: what the tracker learns about one
// actor (eye templates, neutral head, skin model, detector thresholds), saved so a
// later session starts tracking at once instead of cold-starting.
//
// On disk: `<name>.json` (nlohmann_json) plus the two templates as PNG files beside
// it, `<stem>.left_eye.png` and `<stem>.right_eye.png`, named in the JSON. Every file is
// written atomically (faceover/support/atomic_file.h); the PNGs first, the JSON last,
// so a reader never sees a JSON that names missing templates.
// Errors: load() and save() throw faceover::Error naming the file and the field.
#pragma once

#include <array>
#include <filesystem>

#include "faceover/tracker/eyes.h"
#include "faceover/tracker/pose.h"
#include "faceover/tracker/skin.h"

namespace faceover::tracker {

/// The wrinkle detectors, in this order: AU2 forehead, AU4 brow, AU9 nose,
/// AU12 and AU6 crow's-feet (see tracker.h).
inline constexpr std::size_t kWrinkleDetectorCount = 5;

struct DetectorState {
  double threshold = 0;  ///< t(n) at save time
  double c = 0;          ///< the paper's constant c for this detector
};

struct ActorProfile {
  EyeTemplates templates;
  NeutralHead neutral;
  SkinModel skin;
  std::array<DetectorState, kWrinkleDetectorCount> detectors{};
  bool has_detectors = false;

  /// Reads `path` and the PNGs it names (relative to its folder).
  static ActorProfile load(const std::filesystem::path& path);
  /// Writes `path` and the two PNGs beside it.
  void save(const std::filesystem::path& path) const;
};

}  // namespace faceover::tracker
