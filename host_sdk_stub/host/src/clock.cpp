#include "faceover/host/clock.h"

#include <cerrno>
#include <ctime>

#include "faceover/boundary/timecode.h"

namespace faceover::host {

uint64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ull + static_cast<uint64_t>(ts.tv_nsec);
}

Clock::Clock(Timecode start, bool realtime)
    : start_(start), start_frames_(start.to_frame_count()), realtime_(realtime) {}

Timecode Clock::timecode_at(uint64_t index) const {
  // Reduce first so a very long run cannot overflow the addition; plus() wraps at 24 h.
  const int64_t per_day = start_.rate.frames_per_day();
  return Timecode::from_frame_count(start_frames_ + static_cast<int64_t>(index % static_cast<uint64_t>(per_day)),
                                    start_.rate);
}

uint64_t Clock::offset_ns(uint64_t index) const {
  // index * den / num seconds, exactly: whole periods of `num` frames are whole
  // multiples of `den` seconds; only the remainder needs the division, and
  // remainder * den * 1e9 < 60000 * 1001 * 1e9 fits in 64 bits.
  const uint64_t num = start_.rate.num;
  const uint64_t den = start_.rate.den;
  const uint64_t q = index / num;
  const uint64_t r = index % num;
  return q * den * 1'000'000'000u + r * den * 1'000'000'000u / num;
}

VspTick Clock::next() {
  uint64_t now = monotonic_now_ns();
  // Tick 0 is stamped with the very reading that defines t0, so every realtime tick
  // i satisfies host_time_ns(i) >= host_time_ns(0) + offset_ns(i) exactly.
  if (index_ == 0) t0_ns_ = now;
  if (realtime_) {
    const uint64_t due = t0_ns_ + offset_ns(index_);
    last_lateness_ns_ = now > due ? now - due : 0;
    if (now > due + 1'000'000u) ++late_;  // more than 1 ms late
    if (now < due) {
      timespec ts{};
      ts.tv_sec = static_cast<time_t>(due / 1'000'000'000u);
      ts.tv_nsec = static_cast<long>(due % 1'000'000'000u);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
      now = monotonic_now_ns();
    }
  }
  VspTick tick{};
  tick.struct_size = sizeof(VspTick);
  tick.tick_index = index_;
  tick.host_time_ns = now;
  tick.timecode = to_vsp(timecode_at(index_));
  ++index_;
  return tick;
}

}  // namespace faceover::host
