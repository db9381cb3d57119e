// faceover/anim/track_sample.h — what the animation chain takes in, one per camera
// frame, independent of the tracker's own types (the plugin converts).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

namespace faceover::anim {

/// The FACS action units the tracker emits (paper §3.1, Fig. 6), in channel order.
inline constexpr std::array<int, 8> kTrackedAus = {2, 4, 6, 9, 12, 16, 20, 26};
inline constexpr int kTrackedAuCount = static_cast<int>(kTrackedAus.size());

/// Position of FACS AU `au` in kTrackedAus, or nullopt if the chain does not track it.
constexpr std::optional<int> tracked_au_index(int au) {
  for (int i = 0; i < kTrackedAuCount; ++i)
    if (kTrackedAus[static_cast<size_t>(i)] == au) return i;
  return std::nullopt;
}

/// One tracker observation.
struct TrackSample {
  bool found = false;              ///< false: no face this frame (the chain treats it as lost)
  double yaw_rad = 0;              ///< MPEG-4 signs: + turns to the face's left (FAP 49)
  double pitch_rad = 0;            ///< + pitches down (FAP 48)
  double roll_rad = 0;             ///< + rolls to the face's right (FAP 50)
  std::array<float, 8> au{};       ///< activation 0..1 per kTrackedAus (the paper's detectors give 0/1)
  float confidence = 0;            ///< 0..1
  uint64_t source_timestamp_ns = 0;///< capture time of the camera frame (host monotonic clock)
  uint64_t source_sequence = 0;    ///< the camera frame's sequence number
};

}  // namespace faceover::anim
