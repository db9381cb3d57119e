// faceover/host/clock.h — the host's tick clock.
//
// Tick i carries the time address start + i frames (SMPTE, wrapping at 24 h) and
// host_time_ns, the CLOCK_MONOTONIC reading taken when the tick is issued. Offline
// (the default) ticks are issued as fast as the loop runs, so a run's output is the
// same however fast the machine is; with `realtime`, tick i is not issued before
// t0 + i * frame period, where the period is computed exactly from the rational
// rate (i * den * 1e9 / num, no accumulated rounding) and slept on with
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME). A late tick is issued at once
// (never skipped) and counted as late.
//
// Threading: one thread drives a Clock.
#pragma once

#include <cstdint>

#include <vsp/vsp_plugin.h>

#include "faceover/support/timecode.h"

namespace faceover::host {

/// CLOCK_MONOTONIC now, in nanoseconds.
uint64_t monotonic_now_ns();

class Clock {
 public:
  Clock(Timecode start, bool realtime);

  /// Waits (realtime only) and returns tick `tick_index()`, then advances.
  VspTick next();

  [[nodiscard]] const FrameRate& rate() const { return start_.rate; }
  [[nodiscard]] uint64_t tick_index() const { return index_; }
  /// The time address of tick `index`.
  [[nodiscard]] Timecode timecode_at(uint64_t index) const;
  /// Realtime ticks issued after their due time.
  [[nodiscard]] uint64_t late_ticks() const { return late_; }
  /// How long after its due time the last tick was issued (0 when on time or offline).
  [[nodiscard]] uint64_t last_lateness_ns() const { return last_lateness_ns_; }
  /// Nanoseconds from the start to tick `index` at the exact rational rate.
  [[nodiscard]] uint64_t offset_ns(uint64_t index) const;

 private:
  Timecode start_;
  int64_t start_frames_;
  bool realtime_;
  uint64_t index_ = 0;
  uint64_t t0_ns_ = 0;
  uint64_t late_ = 0;
  uint64_t last_lateness_ns_ = 0;
};

}  // namespace faceover::host
