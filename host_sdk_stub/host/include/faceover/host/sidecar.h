// faceover/host/sidecar.h — the JSON-lines face-metadata sidecar (faces.jsonl).
//
// One JSON object per tick on one line, in tick order:
//   {"tick":0,"timecode":"10:00:00:00","rate":"25","drop_frame":false,
//    "host_time_ns":..., "layer_composited":true,"output_dropped":false,
//    "plugin_result":"VSP_OK",
//    "tracked":true,"confidence":0.75,"latency_frames":2,
//    "source_timestamp_ns":..., "source_sequence":...,
//    "face_timecode":"10:00:00:00","faps":{"3":0.25,...},"fapu":[...]}
// "faps" holds only the FAPs whose mask bit is set, keyed by FAP number.
// "output_dropped" is true for a --realtime tick whose output frame was dropped (the
// writers were behind): that tick has no EXR and no preview frame, but it keeps its line
// (the sidecar is the record of every tick).
//
// Crash safety: the file is opened O_APPEND (truncated at start) and each record is
// formatted in memory and written with a single write(2) of the whole line, then
// fdatasync'd. Nothing is buffered in user space, so a crash of the host at any
// point leaves only whole lines of completed ticks; only a power loss in the middle
// of that one write could leave a final line without its '\n', which a reader
// must ignore (the format's one rule for readers). Live readers may tail the file.
//
// Errors: faceover::Error naming the file. Threading: one writer thread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "faceover/host/exr_output.h"

namespace faceover::host {

/// One record as its JSON line (no trailing newline).
std::string face_record_json(const FrameRecord& record, uint64_t host_time_ns);

class FaceSidecar {
 public:
  /// Creates or truncates `path`.
  explicit FaceSidecar(const std::filesystem::path& path);
  ~FaceSidecar();
  FaceSidecar(const FaceSidecar&) = delete;
  FaceSidecar& operator=(const FaceSidecar&) = delete;

  /// Appends one line durably.
  void append(const FrameRecord& record, uint64_t host_time_ns);
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  uint64_t size_bytes_ = 0;  // length of the whole lines written so far
};

}  // namespace faceover::host
