#include "faceover/host/sidecar.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <exception>
#include <nlohmann/json.hpp>

#include "faceover/boundary/timecode.h"
#include "faceover/support/error.h"

namespace faceover::host {

nlohmann::ordered_json camera_state_name(uint32_t state) {
  switch (state) {
    case VSP_CAMERA_NONE: return "none";
    case VSP_CAMERA_STREAMING: return "streaming";
    case VSP_CAMERA_LOST: return "lost";
    case VSP_CAMERA_ENDED: return "ended";
    case VSP_CAMERA_FAILED: return "failed";
    default: return nullptr;
  }
}

std::string face_record_json(const FrameRecord& record, uint64_t host_time_ns) {
  const VspFaceFrame& f = record.face;
  nlohmann::ordered_json j;
  j["tick"] = record.tick_index;
  j["timecode"] = record.timecode.to_string();
  j["rate"] = record.timecode.rate.to_string();
  j["drop_frame"] = record.timecode.rate.drop_frame;
  j["host_time_ns"] = host_time_ns;
  j["layer_composited"] = record.layer_composited;
  j["output_dropped"] = record.output_dropped;
  j["plugin_result"] = vsp_result_name(record.plugin_result);
  j["tracked"] = f.tracked != 0;
  j["confidence"] = f.confidence;
  j["latency_frames"] = f.latency_frames;
  j["source_timestamp_ns"] = f.source_timestamp_ns;
  j["source_sequence"] = f.source_sequence;
  try {
    j["face_timecode"] = timecode_from_vsp(f.timecode).to_string();
  } catch (const std::exception&) {
    j["face_timecode"] = nullptr;  // the plugin stamped an address that does not exist
  }
  nlohmann::ordered_json faps = nlohmann::ordered_json::object();
  for (int n = 0; n < VSP_FAP_COUNT; ++n) {
    if (((f.fap_mask[n / 64] >> (n % 64)) & 1u) != 0) faps[std::to_string(n + 1)] = f.values[n];
  }
  j["faps"] = std::move(faps);
  j["fapu"] = std::vector<float>(f.fapu, f.fapu + VSP_FAPU_COUNT);
  // ABI 1.1 camera health; a 1.0 plugin leaves camera_state 0 and gets null.
  j["camera_state"] = camera_state_name(f.camera_state);
  j["camera_loss_count"] = f.camera_loss_count;
  j["camera_frames_missed"] = f.camera_frames_missed;
  j["camera_frames_dropped"] = f.camera_frames_dropped;
  // A NaN from a plugin would make invalid JSON; the replace handler keeps the line valid.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

FaceSidecar::FaceSidecar(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("sidecar '" + path.string() + "': cannot create: " + std::strerror(errno));
}

FaceSidecar::~FaceSidecar() {
  if (fd_ >= 0) ::close(fd_);
}

void FaceSidecar::append(const FrameRecord& record, uint64_t host_time_ns) {
  const std::string line = face_record_json(record, host_time_ns) + "\n";
  // One write(2) for the whole line: nothing sits in a user-space buffer, so a host
  // crash cannot leave half a record behind.
  ssize_t n = ::write(fd_, line.data(), line.size());
  if (n > 0 && n < static_cast<ssize_t>(line.size())) {
    // A short write: ask for the rest once, so the kernel says why (ENOSPC, EFBIG, ...).
    const ssize_t rest = ::write(fd_, line.data() + n, line.size() - static_cast<size_t>(n));
    n = rest < 0 ? -1 : n + rest;
  }
  if (n != static_cast<ssize_t>(line.size())) {
    const int err = errno;
    // A short write (disk full) would leave a torn line: cut it off again.
    if (n != 0 && ::ftruncate(fd_, static_cast<off_t>(size_bytes_)) != 0) {
      // Nothing more can be done; the reader rule (ignore a line without '\n') covers it.
    }
    errno = err;
    throw Error("sidecar '" + path_.string() + "': write failed: " +
                (n < 0 ? std::string(std::strerror(errno)) : std::string("short write")));
  }
  size_bytes_ += line.size();
  if (::fdatasync(fd_) != 0) throw Error("sidecar '" + path_.string() + "': fdatasync failed: " + std::strerror(errno));
}

}  // namespace faceover::host
