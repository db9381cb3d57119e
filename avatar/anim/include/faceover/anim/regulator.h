// faceover/anim/regulator.h — the frame regulator (paper §3.2.1).
//
// The first link of the chain: on each host clock pulse (tick) it takes the newest
// observation the tracker has handed over since the previous tick, or, when there is
// none (the camera is late, a frame was dropped) or the newest has no face, inserts
// an empty frame that later stages synthesise. Observations that arrive in a burst
// between two ticks are superseded by the newest: the chain runs at the host's rate.
//
// Threading: push() may be called from any thread (the tracking thread) while tick()
// runs on the host thread; both take one short mutex (a struct copy), never block on
// I/O. stats() from any thread.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>

#include "faceover/anim/track_sample.h"

namespace faceover::anim {

struct RegulatorStats {
  uint64_t ticks = 0;          ///< tick() calls
  uint64_t observed = 0;       ///< ticks that took a new observation with a face
  uint64_t empty_late = 0;     ///< empty frames: nothing new since the previous tick
  uint64_t empty_lost = 0;     ///< empty frames: the newest observation had no face
  uint64_t pushed = 0;         ///< push() calls
  uint64_t superseded = 0;     ///< observations replaced by a newer one before any tick took them
  [[nodiscard]] uint64_t empty() const { return empty_late + empty_lost; }
};

/// What one tick yields: a tracked observation, or an empty frame.
struct RegulatedFrame {
  std::optional<TrackSample> sample;  ///< set only when a new observation with found = true arrived
  bool late = false;                  ///< empty because nothing new arrived
  bool lost = false;                  ///< empty because the newest observation had no face
  std::optional<TrackSample> newest;  ///< the newest observation taken this tick (found or not)
};

class FrameRegulator {
 public:
  /// Hands over one observation (any thread). Replaces one not yet taken.
  void push(const TrackSample& sample);
  /// One host clock pulse (host thread).
  RegulatedFrame tick();
  [[nodiscard]] RegulatorStats stats() const;

 private:
  mutable std::mutex mutex_;
  std::optional<TrackSample> pending_;
  RegulatorStats stats_;
};

}  // namespace faceover::anim
