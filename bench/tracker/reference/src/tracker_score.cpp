// tracker_score — scores faceover-track CSVs against face_reference CSVs and prints one
// Markdown table row per clip (issue 12's measures, measures.h; docs/tracker.md).
//
//   tracker_score [--frames <dir>] --clip <name> <set> <tracker.csv> <reference.csv> [--clip ...]
//
// With --frames, each clip's per-frame scores (measures.h FrameScore) are also written to
// <dir>/<name>.frames.csv, so a cell can be traced to its frames.
//
// A cell that misses the bar is marked with '✗'; yaw and pitch correlations are
// held to the bar only where the reference's head moves more than ±5° (the range after
// the correlation). A second table scores the wrinkle AUs against landmark proxies
// (measures.h AuProxyRule; F1 and, in brackets, the proxy's positive frames). Exit codes: 0, 1 (a file is missing or malformed), 2 usage.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "faceover/tracker_reference/measures.h"

namespace {

using namespace faceover::tracker_reference;

std::string cell(double v, const char* fmt, bool meets) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return std::string(buf) + (meets ? "" : " ✗");
}

}  // namespace

int main(int argc, char** argv) {
  struct Clip {
    std::string name, set, tracker, reference;
  };
  const char* usage =
      "usage: tracker_score [--frames <dir>] --clip <name> <set> <tracker.csv> <reference.csv> [--clip ...]\n";
  std::vector<Clip> clips;
  std::string frames_dir;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--frames" && i + 1 < argc) {
      frames_dir = argv[++i];
      continue;
    }
    if (std::string(argv[i]) != "--clip" || i + 4 >= argc) {
      std::fputs(usage, stderr);
      return 2;
    }
    clips.push_back({argv[i + 1], argv[i + 2], argv[i + 3], argv[i + 4]});
    i += 4;
  }
  if (clips.empty()) {
    std::fputs(usage, stderr);
    return 2;
  }
  std::printf("| clip | set | frames | face found | eye median ES | eye p95 ES | eyes ≤ 0.10 ES | roll median ° |"
              " yaw r (ref ±°) | pitch r (ref ±°) | mouth-height r | AU26 F1 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int rc = 0;
  std::string au_table =
      "\n| clip | set | AU2 F1 (proxy frames) | AU4 F1 | AU6 F1 | AU12 F1 | AU6 with AU12 |\n|---|---|---|---|---|---|---|\n";
  const auto f1_cell = [](const F1& f) {
    char buf[64];
    const double v = f.f1();
    if (std::isnan(v)) std::snprintf(buf, sizeof buf, "– (%d)", f.true_pos + f.false_neg);
    else std::snprintf(buf, sizeof buf, "%.2f (%d)", v, f.true_pos + f.false_neg);
    return std::string(buf);
  };
  for (const auto& c : clips) {
    try {
      cv::Size size;
      const auto ref = read_reference_csv(c.reference, &size);
      const auto trk = read_tracker_csv(c.tracker);
      std::vector<FrameScore> per_frame;
      const ClipScore s = score_clip(trk, ref, size, frames_dir.empty() ? nullptr : &per_frame);
      if (!frames_dir.empty()) write_frame_scores_csv(std::filesystem::path(frames_dir) / (c.name + ".frames.csv"), per_frame);
      const bool yaw_moves = s.yaw_range_deg > 5, pitch_moves = s.pitch_range_deg > 5;
      char yaw[64], pitch[64], frames[64];
      std::snprintf(yaw, sizeof yaw, "%s (±%.1f)", cell(s.yaw_r, "%.2f", !yaw_moves || s.yaw_r >= 0.9).c_str(),
                    s.yaw_range_deg);
      std::snprintf(pitch, sizeof pitch, "%s (±%.1f)",
                    cell(s.pitch_r, "%.2f", !pitch_moves || s.pitch_r >= 0.75).c_str(), s.pitch_range_deg);
      std::fprintf(stderr,
                   "tracker_score: %s: roll gain %.2f, roll bias %+.2f°; yaw gain %.2f, pitch gain %.2f (tracker° per reference°); against the "
                   "reference's pitch without the chin: gain %.2f, r %.2f (±%.1f); the reference's own nose offset "
                   "against its yaw (a nose-offset yaw's ceiling): r %.2f; frames where the reference sees faces but not the actor's "
                   "(not scored): %d\n",
                   c.name.c_str(), s.roll_gain, s.roll_bias_deg, s.yaw_gain, s.pitch_gain, s.pitch_no_chin_gain, s.pitch_no_chin_r,
                   s.pitch_no_chin_range_deg, s.yaw_nose_ceiling_r, s.frames_without_actor);
      std::snprintf(frames, sizeof frames, "%d (ref %d)", s.frames, s.reference_frames);
      std::printf("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", c.name.c_str(), c.set.c_str(),
                  frames, cell(100 * s.coverage, "%.1f %%", s.coverage >= 0.99).c_str(),
                  cell(s.eye_median_es, "%.3f", s.eye_median_es <= 0.03).c_str(),
                  cell(s.eye_p95_es, "%.3f", s.eye_p95_es <= 0.06).c_str(),
                  cell(100 * s.eye_within_010, "%.1f %%", true).c_str(),
                  cell(s.roll_median_deg, "%.2f", s.roll_median_deg <= 0.5).c_str(), yaw, pitch,
                  cell(s.mouth_r, "%.2f", s.mouth_r >= 0.9).c_str(), cell(s.au26.f1(), "%.2f", s.au26.f1() >= 0.8).c_str());
      au_table += "| " + c.name + " | " + c.set + " | " + f1_cell(s.au2) + " | " + f1_cell(s.au4) + " | " +
                  f1_cell(s.au6) + " | " + f1_cell(s.au12) + " | " + cell(100 * s.au6_with_au12, "%.0f %%", true) +
                  " |\n";
    } catch (const std::exception& e) {
      std::fprintf(stderr, "tracker_score: %s: %s\n", c.name.c_str(), e.what());
      rc = 1;
    }
  }
  // The wrinkle AUs against landmark proxies (measures.h AuProxyRule): not part of the bar.
  std::printf("%s", au_table.c_str());
  return rc;
}
