#include "faceover/capture/capture_thread.h"

#include <pthread.h>

#include <exception>
#include <utility>

#include "faceover/support/error.h"

namespace faceover::capture {
namespace {

CaptureState from_source_state(SourceState state) {
  switch (state) {
    case SourceState::Streaming: return CaptureState::Streaming;
    case SourceState::Lost: return CaptureState::Lost;
    case SourceState::Reconnecting: return CaptureState::Reconnecting;
    case SourceState::Ended: return CaptureState::Ended;
  }
  return CaptureState::Failed;
}

// With the hand-off's mutex held: the frame waiting in the slot, if any, counted as
// delivered; the slot is empty afterwards.
std::optional<Frame> take_from_slot(std::optional<Frame>& slot, CaptureStats& stats) {
  if (!slot) return std::nullopt;
  std::optional<Frame> frame = std::move(slot);
  slot.reset();
  ++stats.delivered;
  return frame;
}

}  // namespace

std::string_view capture_state_name(CaptureState state) {
  switch (state) {
    case CaptureState::Idle: return "idle";
    case CaptureState::Streaming: return "streaming";
    case CaptureState::Lost: return "lost";
    case CaptureState::Reconnecting: return "reconnecting";
    case CaptureState::Ended: return "ended";
    case CaptureState::Failed: return "failed";
  }
  return "invalid";
}

CaptureThread::CaptureThread(std::string spec, Options options)
    : spec_(std::move(spec)), options_(options) {}

CaptureThread::CaptureThread(std::unique_ptr<Source> source, Options options)
    : options_(options), source_(std::move(source)) {
  if (!source_) throw Error("capture thread: given no source");
}

CaptureThread::~CaptureThread() { stop(); }

void CaptureThread::start() {
  if (thread_.joinable() || finished_) throw Error("capture thread: start() called twice");
  if (!source_) source_ = Source::open(spec_, options_.open);
  info_ = source_->info();
  {
    std::lock_guard lock(mutex_);
    stop_requested_ = false;
    stats_.state = from_source_state(source_->state());
    stats_.source = source_->counters();
  }
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "fo-capture");  // one per camera, in `top -H`
    run();
  });
}

void CaptureThread::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_requested_ = true;
  }
  slot_free_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  if (stats_.state != CaptureState::Ended && stats_.state != CaptureState::Failed)
    stats_.state = CaptureState::Idle;
}

void CaptureThread::run() {
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      if (options_.lossless)
        slot_free_.wait(lock, [this] { return stop_requested_ || !slot_.has_value(); });
      if (stop_requested_) break;
    }
    std::optional<Frame> frame;
    try {
      frame = source_->read(options_.read_timeout);
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      stats_.state = CaptureState::Failed;
      stats_.last_error = e.what();
      stats_.source = source_->counters();
      break;
    }
    const SourceState state = source_->state();
    const SourceCounters counters = source_->counters();
    const bool published = frame.has_value();
    {
      std::lock_guard lock(mutex_);
      stats_.source = counters;
      stats_.state = from_source_state(state);
      if (frame) {
        ++stats_.captured;
        if (slot_) ++stats_.dropped;
        slot_ = std::move(frame);
      }
    }
    if (published) frame_ready_.notify_all();
    if (source_->end_of_stream()) break;
  }
  {
    std::lock_guard lock(mutex_);
    finished_ = true;
  }
  frame_ready_.notify_all();
}

std::optional<Frame> CaptureThread::take_latest() {
  std::optional<Frame> frame;
  {
    std::lock_guard lock(mutex_);
    frame = take_from_slot(slot_, stats_);
  }
  if (frame) slot_free_.notify_one();
  return frame;
}

std::optional<Frame> CaptureThread::wait_latest(std::chrono::milliseconds timeout) {
  std::optional<Frame> frame;
  {
    std::unique_lock lock(mutex_);
    frame_ready_.wait_for(lock, timeout, [this] { return slot_.has_value() || finished_; });
    frame = take_from_slot(slot_, stats_);
  }
  if (frame) slot_free_.notify_one();
  return frame;
}

CaptureStats CaptureThread::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

SourceInfo CaptureThread::info() const { return info_; }

}  // namespace faceover::capture
