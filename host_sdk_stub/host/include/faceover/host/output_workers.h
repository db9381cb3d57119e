// faceover/host/output_workers.h — the tick's hand-off to the threads that write.
//
// The tick thread only ticks: process(), the composite and the hand-off. Everything
// slow — EXR encoding (itself spread over OpenEXR's thread pool), the JSON-lines
// sidecars, the preview's display transform and video encoding, the PNGs — runs on
// two worker threads, each taking frames in tick order:
//   record  — the EXR, then the sidecar line(s) of the same tick (so every record
//             names a frame that exists complete);
//   monitor — the preview frame and the PNG.
// Frames come from a fixed pool of `depth` OutputFrames, allocated once, so a tick never
// allocates: the tick composites straight into a frame's half buffer and copies each
// layer's data window into it. A frame goes back to the pool when both workers are done
// with it.
//
// When every frame is still queued (the writers are behind):
//   offline (lockstep) — acquire() waits, so every file is written and the output is
//                        the same whatever the machine's speed;
//   realtime           — acquire() returns nullptr at once: that tick's outputs are
//                        dropped, counted in dropped(), and the caller logs it with the
//                        tick's timecode. Nothing is dropped silently.
// A dropped frame keeps its sidecar line (the sidecar is the record of every tick): the
// tick hands its records alone to the record worker with submit_records_only(), which
// queues them, without pixels, behind the frames already queued, so the lines stay in
// tick order and the line says "output_dropped":true. They need no frame from the pool,
// so they are never dropped; they are small (one FrameRecord per layer) and the queue of
// them drains as soon as the EXR in front of them is written.
//
// Priority: with `writer_nice` > 0 each worker thread lowers its own scheduling priority
// by that much (setpriority on the thread) before it takes a frame, and anything it
// starts inherits it (OpenEXR's compression pool, when on_record_start creates it on the
// record thread). In --realtime vshost passes 10: when the cores are short, the tick and
// the plugin's threads get the CPU and the writers fall behind — counted, logged drops —
// instead of the writers making the tick late. A refused setpriority is ignored (the
// run stays correct, only less protected).
//
// Errors: a sink that throws stops that worker's writing; the exception is rethrown on
// the tick thread by the next acquire()/submit()/drain(). Threading: acquire(),
// submit() and drain() from one thread (the tick's).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "faceover/host/exr_output.h"
#include "faceover/host/layer.h"

namespace faceover::host {

/// Everything the outputs of one tick need, owned by the frame.
struct OutputFrame {
  uint64_t tick_index = 0;
  uint64_t host_time_ns = 0;
  Timecode timecode;
  Layer composite;                  ///< RGBA16F, whole frame (unused with --no-composite)
  std::vector<Layer> layers;        ///< RGBA16F copies of each layer's data window
  std::vector<FrameRecord> records; ///< one per layer
  /// True for submit_records_only(): no pixels, only the records of a dropped tick.
  bool records_only = false;
};

class OutputWorkers {
 public:
  using Sink = std::function<void(const OutputFrame&)>;

  /// `depth` frames of `width` x `height` with `layer_count` layers. An empty sink has
  /// no thread.
  /// `on_record_start` runs once on the record thread, after its priority is set and
  /// before its first frame; if it throws, the error reaches the tick thread like a sink's.
  /// Returns once every worker thread has started (priority set, on_record_start done):
  /// a first tick right after it met them starting up (the OpenEXR pool being made)
  /// and its hand-off took 4-13 ms (--tick-log).
  OutputWorkers(int width_px, int height_px, std::size_t layer_count, std::size_t depth, bool realtime, Sink record,
                Sink monitor, int writer_nice = 0, std::function<void()> on_record_start = {});
  /// Stops the workers; frames still queued are not written (call drain() first).
  ~OutputWorkers();
  OutputWorkers(const OutputWorkers&) = delete;
  OutputWorkers& operator=(const OutputWorkers&) = delete;

  /// A free frame to fill; offline waits for one, realtime returns nullptr when none is
  /// free (counted in dropped()).
  OutputFrame* acquire();
  /// Hands a filled frame to the workers, in tick order.
  void submit(OutputFrame* frame);
  /// Realtime drop: hands the tick's records (their output_dropped set by the caller) to
  /// the record sink as an OutputFrame with records_only set and no pixels, in tick order
  /// behind the frames already submitted. Never blocks, never drops. No-op without a
  /// record sink.
  void submit_records_only(uint64_t tick_index, uint64_t host_time_ns, const std::vector<FrameRecord>& records);
  /// Waits until every submitted frame (and records-only entry) has been written.
  void drain();
  [[nodiscard]] uint64_t dropped() const { return dropped_; }
  /// Wall time the record / monitor sink spent per frame (mean and max over the frames
  /// it took), for the log: where a realtime run's drops come from. 0 without that sink.
  struct SinkTiming {
    uint64_t frames = 0, total_ns = 0, max_ns = 0;
  };
  [[nodiscard]] SinkTiming record_timing() const;
  [[nodiscard]] SinkTiming monitor_timing() const;
  /// Frames queued or being written now (for the log).
  [[nodiscard]] std::size_t in_flight() const;

 private:
  struct Worker {
    Sink sink;
    std::deque<OutputFrame*> queue;
    std::condition_variable wake;
    std::thread thread;
    SinkTiming timing;  // under mutex_
  };
  void run(Worker& w);
  void release(OutputFrame* frame);
  void rethrow_locked();

  bool realtime_;
  int writer_nice_ = 0;
  std::function<void()> on_record_start_;
  std::vector<std::unique_ptr<OutputFrame>> frames_;
  std::vector<int> users_;  // per frame index: workers still holding it
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  std::deque<OutputFrame*> free_;
  std::vector<std::unique_ptr<Worker>> workers_;
  Worker* record_ = nullptr;  // the record sink's worker, if any
  std::deque<std::unique_ptr<OutputFrame>> records_only_;  // queued records-only entries
  bool stop_ = false;
  std::size_t started_ = 0;  // worker threads that are past their start-up
  std::condition_variable started_cv_;
  std::exception_ptr error_;
  uint64_t dropped_ = 0;
};

}  // namespace faceover::host
