// faceover/capture/source.h — one interface for every face-camera input.
//
// The plugin, faceover-track and the operator UI open cameras the same way:
//
//   auto source = faceover::capture::Source::open("gige:Aravis-Fake-GV01?format=BayerRG8");
//   while (auto frame = source->read(std::chrono::milliseconds(100))) { … frame->bgr … }
//
// A Source is one device or file. It is NOT thread-safe: one thread opens, reads and
// destroys it. To capture on a thread of its own with a never-blocking hand-off, use
// CaptureThread (capture_thread.h, included at the end of this header).
//
// Live sources (gige:, v4l2:) handle their own loss: when no frame arrives for
// OpenOptions::loss_timeout (or Aravis reports the control channel lost), read() returns
// nullopt, state() becomes Lost and counters().losses grows; later read() calls try to
// reopen the same device with exponential back-off (state Reconnecting) and frames flow
// again when it is back. A reopen attempt runs inside read() and may take longer than the
// read timeout (device discovery); CaptureThread keeps that off the consumer's thread.
//
// Errors: open() and reconfigure() throw faceover::Error naming the spec part, the device
// or the file at fault. read() does not throw for device trouble (that is loss); it throws
// only for a file that turns out to be corrupt mid-way (the message names the file).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "faceover/capture/frame.h"
#include "faceover/capture/spec.h"

namespace faceover::capture {

enum class SourceState : uint32_t {
  Streaming = 1,  ///< open and delivering (or able to deliver) frames
  Lost,           ///< the device stopped delivering; a reopen is scheduled
  Reconnecting,   ///< a reopen attempt is in progress or failed and will be retried
  Ended,          ///< a file reached its end (never for live sources)
};

std::string_view source_state_name(SourceState state);

/// Counters since open(); they never decrease.
struct SourceCounters {
  uint64_t frames_delivered = 0;   ///< frames returned by read()
  uint64_t frames_incomplete = 0;  ///< frames that arrived incomplete/corrupt (dropped unless
                                   ///< OpenOptions::deliver_incomplete)
  uint64_t frames_missing = 0;     ///< frames that never arrived: gaps in the device's frame
                                   ///< ids (camera or transport dropped them)
  uint64_t frames_skipped = 0;     ///< realtime file playback: frames skipped as late
  uint64_t losses = 0;             ///< times the device was declared lost
  uint64_t reconnects = 0;         ///< successful reopens after a loss
};

/// What the source currently delivers.
struct SourceInfo {
  std::string description;  ///< e.g. "gige:Aravis-Fake-GV01 (Aravis Fake GV01)"
  PixelFormat format{};     ///< delivered pixel format (before conversion to BGR)
  int width_px = 0;
  int height_px = 0;
  double fps = 0.0;         ///< nominal rate; 0 when unknown
};

/// Behaviour knobs that are not part of the spec string.
struct OpenOptions {
  /// No frame for this long while streaming → the device is declared lost.
  std::chrono::milliseconds loss_timeout{500};
  /// First wait before a reopen attempt; doubled after every failed attempt up to the max.
  /// The max is short on purpose: a GigE reopen attempt already takes about 1 s when the
  /// camera is absent (Aravis' discovery waits that long for an answer), so attempts are
  /// at most ~1.25 s apart and a camera that comes back is streaming again within about
  /// 1.5 s of answering (issue 15: within 2 s). A 2 s cap made that up to 3 s.
  std::chrono::milliseconds reconnect_backoff_initial{100};
  std::chrono::milliseconds reconnect_backoff_max{250};
  /// Buffers in the device/driver pool (GigE stream buffers, V4L2 mmap buffers).
  uint32_t buffer_count = 8;
  /// Deliver frames the transport flagged incomplete (status Incomplete) instead of
  /// dropping them; they are counted either way.
  bool deliver_incomplete = false;
};

class Source {
 public:
  virtual ~Source();
  Source(const Source&) = delete;
  Source& operator=(const Source&) = delete;

  /// Parses `spec` (see spec.h) and opens it. Throws faceover::Error.
  static std::unique_ptr<Source> open(const std::string& spec, const OpenOptions& options = {});
  static std::unique_ptr<Source> open(const SourceSpec& spec, const OpenOptions& options = {});

  /// The next frame, waiting at most `timeout` for it. nullopt on timeout, loss, or end of
  /// a file (then end_of_stream() is true). Lock-step files never wait.
  virtual std::optional<Frame> read(std::chrono::milliseconds timeout) = 0;

  /// True once a file source has delivered its last frame (never for live sources).
  virtual bool end_of_stream() const = 0;

  virtual SourceState state() const = 0;
  virtual SourceCounters counters() const = 0;
  virtual SourceInfo info() const = 0;

  /// Changes size / pixel format / frame rate while open (the stream is restarted where
  /// the device needs it). Fields left unset keep their current value. Throws
  /// faceover::Error naming the setting the device refused.
  virtual void reconfigure(const StreamSettings& settings) = 0;

 protected:
  Source() = default;
};

}  // namespace faceover::capture

// The contract promises CaptureThread alongside Source.
#include "faceover/capture/capture_thread.h"
