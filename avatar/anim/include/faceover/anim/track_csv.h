// faceover/anim/track_csv.h — the tracker's CSV (faceover-track output) as TrackSamples.
//
// The header must begin with exactly these columns (more may follow, and are ignored):
//   frame,found,left_eye_x,left_eye_y,right_eye_x,right_eye_y,yaw_deg,pitch_deg,roll_deg,
//   mouth_width,mouth_height,au2,au4,au6,au9,au12,au16,au20,au26
// Angles are degrees with MPEG-4 signs; found and the AU columns are 0/1 (AUs may be
// fractions 0..1). Rows with found = 0 may leave the other columns empty.
// If the header also has columns named sequence, timestamp_ns and confidence (as
// faceover-track writes them), they give source_sequence, source_timestamp_ns and
// confidence; otherwise source_sequence is the frame column, source_timestamp_ns is
// frame × frame duration at the given rate and confidence is 1 when found. Columns
// au<N>_activation (faceover-track writes them: the level for the mouth AUs 16/20/26,
// the 0/1 state for the wrinkle AUs) take the place of the 0/1 au<N> columns.
//
// Errors: faceover::Error "<file>:<line>: column <name>: <what>".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "faceover/anim/track_sample.h"
#include "faceover/support/timecode.h"

namespace faceover::anim {

struct TrackRow {
  long long frame = 0;
  TrackSample sample;
};

[[nodiscard]] std::vector<TrackRow> parse_track_csv(const std::string& text, const std::string& source,
                                                    const faceover::FrameRate& rate);
[[nodiscard]] std::vector<TrackRow> read_track_csv(const std::filesystem::path& path, const faceover::FrameRate& rate);

}  // namespace faceover::anim
