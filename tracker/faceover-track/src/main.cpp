// faceover-track — the face tracker over a camera or a file.
//
//   faceover-track --input <camera spec or file> [--profile actor.json]
//                  [--save-profile actor.json] --csv out.csv [--overlay out.mp4]
//                  [--max-frames N] [--set key=value ...]
//
// --input takes a faceover::capture spec (gige:…, v4l2:/dev/videoN, file:<path>, see
// faceover/capture/spec.h); a bare path that exists is read as file:<path> (lock-step).
// Exit codes: 0 done, 1 runtime failure (input, output, profile), 2 usage error.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/videoio.hpp>

#include "csv.h"
#include "faceover/capture/source.h"
#include "faceover/support/atomic_file.h"
#include "faceover/support/error.h"
#include "faceover/tracker/tracker.h"

namespace {

namespace fs = std::filesystem;
using namespace faceover;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct Args {
  std::string input, profile, save_profile, csv, overlay;
  long long max_frames = -1;
  tracker::TrackerConfig config;  ///< the defaults, changed by --set key=value
};

constexpr const char* kUsage =
    "usage: faceover-track --input <camera spec or file> [--profile actor.json]\n"
    "                      [--save-profile actor.json] --csv out.csv [--overlay out.mp4]\n"
    "                      [--max-frames N] [--set key=value ...]\n"
    "  --input         gige:<id>, v4l2:/dev/videoN, file:<path> or a path to a video file\n"
    "  --profile       start from an actor profile (eye templates, neutral head, thresholds)\n"
    "  --save-profile  write the profile learnt during this run\n"
    "  --csv           one row per input frame (columns in docs/tracker.md)\n"
    "  --overlay       the tracker's feedback display as a video (.mp4 or .avi)\n"
    "  --max-frames    stop after N frames (live cameras run until Ctrl-C otherwise)\n"
    "  --set           a tracker option (docs/tracker.md): eye_centres=darkest|gradient,\n"
    "                  eye_refine=0|1, face_box_eyes=0|1, pose=paper|points|points_pitch|fused|cylinder,\n"
    "                  recovery=widen|cascade, recovery_eye_centres=darkest|gradient, recovery_face=largest|actor,\n"
    "                  mouth_open=fixed|calibrated, mouth_neutral=first|lowest, mouth_margin=<ES>,\n"
    "                  nose_depth=<ES>, eye_offset=<ES>, eye_subpixel=0|1, eye_opening=0|1,\n"
    "                  eye_report=iris|match|mean,\n"
    "                  eye_refine_reach=<ES>, eye_refine_down=<ES>, eye_roll_follow=0|1, brow_check=0|1,\n"
    "                  recheck=<frames>, recheck_iris_band=<ES>, neutral_scale=<factor>,\n"
    "                  au12=corners|crows, lip_corner_pull=<ES>,\n"
    "                  brows=wrinkles|position, wrinkle_illum=0|1\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError("flag " + k + " needs a value");
      return argv[++i];
    };
    if (k == "--input") a.input = value();
    else if (k == "--profile") a.profile = value();
    else if (k == "--save-profile") a.save_profile = value();
    else if (k == "--csv") a.csv = value();
    else if (k == "--overlay") a.overlay = value();
    else if (k == "--set") {
      const std::string v = value();
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("flag --set needs key=value, got '" + v + "'");
      try {
        tracker::set_option(a.config, v.substr(0, eq), v.substr(eq + 1));
      } catch (const Error& e) {
        throw UsageError(std::string("--set: ") + e.what());
      }
    }
    else if (k == "--max-frames") {
      const std::string v = value();
      try {
        std::size_t used = 0;
        a.max_frames = std::stoll(v, &used);
        if (used != v.size() || a.max_frames < 0) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        throw UsageError("flag --max-frames needs a non-negative integer, got '" + v + "'");
      }
    } else if (k == "--help" || k == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else {
      throw UsageError("unknown flag '" + k + "'");
    }
  }
  if (a.input.empty()) throw UsageError("missing --input");
  if (a.csv.empty()) throw UsageError("missing --csv");
  return a;
}

std::string to_spec(const std::string& input) {
  // A spec names its kind before the first ':'; an existing path without one is a file.
  const auto colon = input.find(':');
  const bool has_kind = colon != std::string::npos && input.find('/') > colon;
  if (!has_kind || (fs::exists(input) && input.rfind("file:", 0) != 0)) return "file:" + input;
  return input;
}

int run(const Args& a) {
  std::optional<tracker::ActorProfile> profile;
  if (!a.profile.empty()) profile = tracker::ActorProfile::load(a.profile);
  tracker::FaceTracker tracker(a.config, profile);
  auto source = capture::Source::open(to_spec(a.input));

  std::string csv = tracker::cli::csv_header();
  const fs::path overlay_part = a.overlay.empty() ? fs::path() : fs::path(a.overlay + ".part" + fs::path(a.overlay).extension().string());
  cv::VideoWriter writer;
  uint64_t frame_index = 0, found = 0;
  while (!g_stop && (a.max_frames < 0 || (long long)frame_index < a.max_frames)) {
    std::optional<capture::Frame> frame = source->read(std::chrono::milliseconds(1000));
    if (!frame) {
      if (source->end_of_stream()) break;
      continue;  // a live camera's timeout or loss: the source reconnects by itself
    }
    const tracker::Observation obs = tracker.track(frame->bgr, frame->timestamp_ns);
    found += obs.found;
    csv += tracker::cli::csv_row(frame_index, frame->sequence, obs);
    if (!a.overlay.empty() && !frame->bgr.empty()) {
      if (!writer.isOpened()) {
        const std::string ext = fs::path(a.overlay).extension().string();
        const int fourcc = ext == ".avi" ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G') : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
        const double fps = source->info().fps > 0 ? source->info().fps : 25.0;
        if (!writer.open(overlay_part.string(), fourcc, fps, frame->bgr.size()))
          throw Error("--overlay " + a.overlay + ": cannot open a video writer for this file type");
      }
      cv::Mat shown = frame->bgr.clone();
      tracker.draw_feedback(shown, obs);
      writer.write(shown);
    }
    ++frame_index;
  }
  if (writer.isOpened()) {
    writer.release();
    write_file_atomic_with(a.overlay, [&](const fs::path& tmp) { fs::rename(overlay_part, tmp); });
  }
  write_file_atomic(a.csv, csv);
  if (!a.save_profile.empty()) {
    if (!tracker.has_templates()) throw Error("--save-profile " + a.save_profile + ": no face was found, nothing to save");
    tracker.profile().save(a.save_profile);
  }
  std::fprintf(stderr, "faceover-track: %llu frames, eyes found on %llu\n", (unsigned long long)frame_index,
               (unsigned long long)found);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  Args args;
  try {
    args = parse(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "faceover-track: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "faceover-track: %s\n", e.what());
    return 1;
  }
}
