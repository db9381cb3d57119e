#include "faceover/capture/source.h"

#include <ctime>

#include "faceover/support/error.h"
#include "sources.h"

namespace faceover::capture {

Source::~Source() = default;

std::string_view source_state_name(SourceState state) {
  switch (state) {
    case SourceState::Streaming: return "streaming";
    case SourceState::Lost: return "lost";
    case SourceState::Reconnecting: return "reconnecting";
    case SourceState::Ended: return "ended";
  }
  return "invalid";
}

std::unique_ptr<Source> Source::open(const std::string& spec, const OpenOptions& options) {
  return open(SourceSpec::parse(spec), options);
}

std::unique_ptr<Source> Source::open(const SourceSpec& spec, const OpenOptions& options) {
  switch (spec.kind) {
    case SourceKind::Gige: return detail::open_gige_source(spec, options);
    case SourceKind::V4l2: return detail::open_v4l2_source(spec, options);
    case SourceKind::File: return detail::open_file_source(spec, options);
  }
  throw Error("capture spec '" + spec.text + "': no source kind set");
}

namespace detail {

uint64_t monotonic_now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<uint64_t>(ts.tv_nsec);
}

}  // namespace detail
}  // namespace faceover::capture
