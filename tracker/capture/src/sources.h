// Internal: one factory per source kind, called by Source::open.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>

#include "faceover/capture/source.h"

namespace faceover::capture::detail {

std::unique_ptr<Source> open_file_source(const SourceSpec& spec, const OpenOptions& options);
std::unique_ptr<Source> open_gige_source(const SourceSpec& spec, const OpenOptions& options);
std::unique_ptr<Source> open_v4l2_source(const SourceSpec& spec, const OpenOptions& options);

/// CLOCK_MONOTONIC now, in ns: the clock every live Frame::timestamp_ns is on.
uint64_t monotonic_now_ns();

}  // namespace faceover::capture::detail
