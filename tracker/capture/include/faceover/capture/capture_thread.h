// faceover/capture/capture_thread.h — capture on a thread of its own, hand off the newest.
//
// CaptureThread owns a Source and reads it continuously on its own std::thread. Frames go
// into a one-slot hand-off: a new frame replaces one the consumer has not taken yet (the
// replaced one is counted in Stats::dropped), so a slow consumer never stalls the camera
// and take_latest() never waits for the camera. Losses and reconnects are the Source's
// own (source.h); the thread just keeps calling read(), so a dead camera costs the
// consumer nothing but an empty take_latest().
//
// For deterministic offline work (lock-step file playback) set Options::lossless: the
// capture thread then waits until the consumer has taken a frame before reading the next,
// so every frame is delivered in order.
//
// Threading: start(), stop() and the destructor from the owning thread; take_latest(),
// wait_latest() and stats() from any thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "faceover/capture/source.h"

namespace faceover::capture {

enum class CaptureState : uint32_t {
  Idle = 1,      ///< not started, or stopped
  Streaming,     ///< the source is delivering
  Lost,          ///< the source lost its device; it will reopen it
  Reconnecting,  ///< a reopen is being attempted
  Ended,         ///< a file source ended; the thread has finished
  Failed,        ///< read() threw (corrupt file); Stats::last_error says why
};

std::string_view capture_state_name(CaptureState state);

struct CaptureStats {
  CaptureState state = CaptureState::Idle;
  uint64_t captured = 0;    ///< frames the source delivered to the thread
  uint64_t delivered = 0;   ///< frames the consumer took
  uint64_t dropped = 0;     ///< frames replaced in the hand-off before the consumer took them
  SourceCounters source;    ///< the source's own counters (incomplete, missing, losses, …)
  std::string last_error;   ///< set in state Failed
};

struct CaptureOptions {
  OpenOptions open;
  /// How long one read() may wait; bounds how quickly stop() is honoured.
  std::chrono::milliseconds read_timeout{50};
  /// Wait for the consumer instead of dropping (see header comment).
  bool lossless = false;
};

class CaptureThread {
 public:
  using Options = CaptureOptions;

  /// Opens `spec` when start() is called.
  explicit CaptureThread(std::string spec, Options options = {});
  /// Takes an already open source (tests, benches, callers that open themselves).
  explicit CaptureThread(std::unique_ptr<Source> source, Options options = {});
  ~CaptureThread();
  CaptureThread(const CaptureThread&) = delete;
  CaptureThread& operator=(const CaptureThread&) = delete;

  /// Opens the source (if constructed from a spec) on the calling thread — so a bad spec,
  /// a missing file or an absent camera throws faceover::Error here — then starts the
  /// capture thread. Calling start() twice throws.
  void start();
  /// Asks the thread to finish and joins it (at most about read_timeout, or one reopen
  /// attempt). Idempotent; the destructor calls it.
  void stop();

  /// The newest frame not yet taken, without waiting. nullopt when there is none.
  std::optional<Frame> take_latest();
  /// Like take_latest() but waits up to `timeout` for a frame to arrive.
  std::optional<Frame> wait_latest(std::chrono::milliseconds timeout);

  CaptureStats stats() const;

  /// Source information as of start() (description, format, size, rate).
  SourceInfo info() const;

 private:
  void run();
  void publish(Frame&& frame);

  std::string spec_;
  Options options_;
  std::unique_ptr<Source> source_;
  SourceInfo info_;
  std::thread thread_;

  mutable std::mutex mutex_;
  std::condition_variable frame_ready_;
  std::condition_variable slot_free_;
  std::optional<Frame> slot_;
  bool stop_requested_ = false;
  bool finished_ = false;
  CaptureStats stats_;
};

}  // namespace faceover::capture
