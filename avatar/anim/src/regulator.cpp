#include "faceover/anim/regulator.h"

namespace faceover::anim {

void FrameRegulator::push(const TrackSample& sample) {
  std::lock_guard lock(mutex_);
  if (pending_) ++stats_.superseded;
  pending_ = sample;
  ++stats_.pushed;
}

RegulatedFrame FrameRegulator::tick() {
  std::optional<TrackSample> taken;
  {
    std::lock_guard lock(mutex_);
    taken.swap(pending_);
    ++stats_.ticks;
    if (!taken) {
      ++stats_.empty_late;
    } else if (!taken->found) {
      ++stats_.empty_lost;
    } else {
      ++stats_.observed;
    }
  }
  RegulatedFrame out;
  out.newest = taken;
  if (!taken) {
    out.late = true;
  } else if (!taken->found) {
    out.lost = true;
  } else {
    out.sample = taken;
  }
  return out;
}

RegulatorStats FrameRegulator::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace faceover::anim
