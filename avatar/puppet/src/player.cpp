// The offline .fap player; see the header.
#include "faceover/puppet/player.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "faceover/colour/colour.h"
#include "faceover/colour/png.h"
#include "faceover/model/texture.h"
#include "faceover/model/view.h"
#include "faceover/puppet/deformer.h"
#include "faceover/puppet/gpu_deformation.h"
#include "faceover/support/error.h"

namespace faceover::puppet {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

std::string frame_name(int index, const char* extension) {
  char name[40];
  std::snprintf(name, sizeof name, "frame_%06d.%s", index, extension);
  return name;
}

FrameRate rate_from_fps(double fps, const std::filesystem::path& fap_path) {
  for (const char* text : {"23.976", "24", "25", "29.97", "30", "50", "59.94", "60"}) {
    const FrameRate r = FrameRate::parse(text);
    if (std::abs(r.fps() - fps) < 0.01) return r;
  }
  throw Error(fap_path.string() + ": fps " + std::to_string(fps) +
              " is not a timecode rate (23.976, 24, 25, 29.97, 30, 50, 59.94, 60); give a --timecode-sidecar");
}

}  // namespace

std::vector<Timecode> read_timecode_sidecar(const std::filesystem::path& path, size_t expected_frames) {
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot open the timecode sidecar");
  std::string line;
  int line_no = 1;
  if (!std::getline(in, line) || split(line).size() < 3 || split(line)[0] != "frame" || split(line)[1] != "timecode" ||
      split(line)[2] != "rate")
    throw Error(path.string() + ":1: the header must start frame,timecode,rate");
  std::vector<Timecode> out;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto cells = split(line);
    const std::string where = path.string() + ":" + std::to_string(line_no) + ": ";
    if (cells.size() < 3) throw Error(where + "needs frame,timecode,rate");
    if (cells[0] != std::to_string(out.size())) throw Error(where + "frame " + cells[0] + " where " + std::to_string(out.size()) + " was expected");
    try {
      out.push_back(Timecode::parse(cells[1], FrameRate::parse(cells[2])));
    } catch (const Error& e) {
      throw Error(where + e.what());
    }
  }
  if (out.size() != expected_frames)
    throw Error(path.string() + ": " + std::to_string(out.size()) + " rows for " + std::to_string(expected_frames) + " FAP frames");
  return out;
}

std::vector<PlayedFrame> play_fap(const model::AvatarPackage& package, const std::filesystem::path& fap_path,
                                  const std::filesystem::path& out_dir, const PlayerOptions& options) {
  const anim::FapFile fap = anim::read_fap_file(fap_path);
  if (fap.frames.empty()) throw Error(fap_path.string() + ": no frames");
  std::optional<std::filesystem::path> sidecar = options.timecode_sidecar;
  if (!sidecar && std::filesystem::exists(anim::timecode_sidecar_path(fap_path))) sidecar = anim::timecode_sidecar_path(fap_path);
  std::vector<Timecode> timecodes;
  if (sidecar) {
    timecodes = read_timecode_sidecar(*sidecar, fap.frames.size());
  } else {
    const FrameRate rate = rate_from_fps(fap.fps, fap_path);
    for (size_t i = 0; i < fap.frames.size(); ++i) timecodes.push_back(Timecode::from_frame_count(static_cast<int64_t>(i), rate));
  }

  const auto config = colour::ColourConfig::resolve(options.ocio_config.empty() ? std::nullopt : std::optional(options.ocio_config));
  const std::string working = options.working_space.empty() ? config.working_space() : options.working_space;
  model::Head head = package.head;
  head.texture = model::texture_in_working_space(head.texture, package.info.texture_colour_space, config, working);
  Deformer deformer(head, package_weights(package, options.method));
  // The live layer's antialiasing (GL multisampling); float precision, as the EXR
  // writer rounds to half itself.
  render::Renderer renderer(options.width_px, options.height_px,
                            render::TargetOptions{options.supersample, render::Antialiasing::Multisample,
                                                  render::Precision::Float32});
  model::AvatarView view(renderer, deformer.posed());
  std::optional<GpuDeformation> gpu;
  if (options.deform == DeformPath::Gpu) gpu.emplace(deformer, renderer);
  float height = (head.y_max - head.y_min) * 1.15f;
  glm::vec3 target(0.0f, 0.5f * (head.y_min + head.y_max), 0.0f);
  if (options.close_up_fdp) {
    const auto it = head.fdps.find(*options.close_up_fdp);
    if (it == head.fdps.end()) throw Error("close-up: the avatar has no FDP " + *options.close_up_fdp);
    if (!(options.close_up_height_m > 0.0f)) throw Error("close-up: the height must be positive");
    target = it->second.position;
    height = options.close_up_height_m;
  }
  const auto camera = render::Camera::perspective(target + glm::vec3(0, 0, 1), target, {0, 1, 0}, 2 * std::atan(height / 2),
                                                  static_cast<float>(options.width_px) / static_cast<float>(options.height_px),
                                                  0.1f, 5.0f);
  std::optional<colour::Processor> to_display;
  if (options.write_png) to_display = config.display_view(working, config.default_display(), config.default_view(config.default_display()));

  std::filesystem::create_directories(out_dir);
  std::vector<PlayedFrame> played;
  for (size_t i = 0; i < fap.frames.size(); ++i) {
    const FacePose pose = pose_from_faps(fap.frames[i], deformer.fapu());
    ImageRGBA frame;
    if (gpu) {
      gpu->update(pose);
      frame = renderer.render(gpu->draw_items(view), camera, glm::vec4(0.0f), options.lighting);
    } else {
      deformer.deform(pose);
      frame = view.render(camera, glm::mat4(1.0f), options.lighting);
    }
    PlayedFrame p;
    p.index = static_cast<int>(i);
    p.timecode = timecodes[i];
    p.exr = out_dir / frame_name(p.index, "exr");
    model::write_exr(p.exr, frame, working, p.timecode);
    if (to_display) {
      colour::PngOptions png;
      png.background = {0.18f, 0.18f, 0.18f, 1.0f};
      colour::write_display_png(out_dir / frame_name(p.index, "png"), frame, &*to_display, png);
    }
    played.push_back(p);
  }
  return played;
}

}  // namespace faceover::puppet
