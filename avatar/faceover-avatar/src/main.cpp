// faceover-avatar — builds avatar packages from two photos (paper §2), previews them,
// and writes the embedded default avatar.
//
//   faceover-avatar build --front front.jpg --side side.jpg --markup markup.json --out avatar/
//                         [--name NAME] [--ocio-config FILE]
//   faceover-avatar preview avatar/ --png out.png [--views 8] [--columns 4] [--tile 320]
//                         [--ocio-config FILE]
//   faceover-avatar default --out dir/
//   faceover-avatar photograph avatar/ --out dir/    (synthetic front.png, side.png and
//                         markup.json of a package, from its known FDPs: demo input)
//   faceover-avatar animate avatar/ --fap FILE.fap [--timecode-sidecar F] --out DIR
//                         [--size WxH] [--weights smooth|barycentric] [--deform cpu|gpu] [--png]
//                         [--ocio-config FILE]
//                         (renders the .fap onto the avatar: DIR/frame_NNNNNN.exr with timecode)
// build and default also compute the puppetry weights into the package (puppetry.bin).
//
// Exit status: 0 success, 1 runtime failure, 2 usage error. Errors go to stderr.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "faceover/colour/colour.h"
#include "faceover/colour/png.h"
#include "faceover/model/build.h"
#include "faceover/model/package.h"
#include "faceover/model/synthetic.h"
#include "faceover/model/view.h"
#include "faceover/puppet/player.h"
#include "faceover/puppet/weights.h"
#include "faceover/support/error.h"

namespace {

struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* kUsage =
    "usage:\n"
    "  faceover-avatar build --front FRONT --side SIDE --markup MARKUP.json --out DIR [--name NAME] [--ocio-config FILE]\n"
    "  faceover-avatar preview DIR --png OUT.png [--views N] [--columns N] [--tile PX] [--ocio-config FILE]\n"
    "  faceover-avatar default --out DIR\n"
    "  faceover-avatar photograph DIR --out PHOTO_DIR\n"
    "  faceover-avatar animate DIR --fap FILE.fap [--timecode-sidecar FILE] --out DIR [--size WxH]\n"
    "                  [--weights smooth|barycentric] [--deform cpu|gpu] [--png] [--ocio-config FILE]\n"
    "                  [--close-up FDP [--close-up-mm MM]]   (aim at one FDP, e.g. 3.5 = left eye)\n";

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> flags;
};

Args parse(int argc, char** argv, const std::vector<std::string>& known, const std::vector<std::string>& switches = {}) {
  Args a;
  for (int i = 2; i < argc; ++i) {
    std::string s = argv[i];
    if (s.rfind("--", 0) == 0) {
      if (std::find(switches.begin(), switches.end(), s) != switches.end()) {
        a.flags[s] = "1";
        continue;
      }
      if (std::find(known.begin(), known.end(), s) == known.end()) throw Usage("unknown flag " + s);
      if (i + 1 >= argc) throw Usage(s + " needs a value");
      a.flags[s] = argv[++i];
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

std::string need(const Args& a, const std::string& flag) {
  auto it = a.flags.find(flag);
  if (it == a.flags.end()) throw Usage("missing " + flag);
  return it->second;
}

int to_int(const Args& a, const std::string& flag, int fallback, int lo, int hi) {
  auto it = a.flags.find(flag);
  if (it == a.flags.end()) return fallback;
  try {
    size_t pos = 0;
    const int v = std::stoi(it->second, &pos);
    if (pos != it->second.size() || v < lo || v > hi) throw std::invalid_argument("range");
    return v;
  } catch (const std::exception&) {
    throw Usage(flag + " must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
  }
}

std::optional<std::string> opt(const Args& a, const std::string& flag) {
  auto it = a.flags.find(flag);
  if (it == a.flags.end()) return std::nullopt;
  return it->second;
}

int cmd_build(int argc, char** argv) {
  const Args a = parse(argc, argv, {"--front", "--side", "--markup", "--out", "--name", "--ocio-config"});
  if (!a.positional.empty()) throw Usage("unexpected argument " + a.positional.front());
  faceover::model::BuildFiles f;
  f.front = need(a, "--front");
  f.side = need(a, "--side");
  f.markup = need(a, "--markup");
  f.out_dir = need(a, "--out");
  f.ocio_config = opt(a, "--ocio-config");
  if (auto n = opt(a, "--name")) f.name = *n;
  const auto t0 = std::chrono::steady_clock::now();
  faceover::model::build_avatar_package(f, {}, [&](const std::string& line) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stdout, "[%6.2f s] %s\n", s, line.c_str());
    std::fflush(stdout);
  });
  // The puppetry weights (paper §3.2.5) go into the package as it is finished.
  const auto pkg = faceover::model::load_package(f.out_dir);
  faceover::puppet::write_package_with_puppetry(f.out_dir, pkg.head, pkg.info);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stdout, "[%6.2f s] puppetry weights\n", s);
  return 0;
}

int cmd_preview(int argc, char** argv) {
  const Args a = parse(argc, argv, {"--png", "--views", "--columns", "--tile", "--ocio-config"});
  if (a.positional.size() != 1) throw Usage("preview takes one package folder");
  const std::string png = need(a, "--png");
  const int views = to_int(a, "--views", 8, 1, 64), columns = to_int(a, "--columns", 4, 1, 64),
            tile = to_int(a, "--tile", 320, 32, 2048);
  const auto cfg = faceover::colour::ColourConfig::resolve(opt(a, "--ocio-config"));
  const auto pkg = faceover::model::load_package(a.positional.front());
  const auto sheet = faceover::model::turntable(pkg.head, tile, views, columns);
  const std::string display = cfg.default_display();
  const auto to_display = cfg.display_view(pkg.info.texture_colour_space, display, cfg.default_view(display));
  faceover::colour::PngOptions png_options;
  png_options.background = {0.18f, 0.18f, 0.18f, 1.0f};
  faceover::colour::write_display_png(png, sheet, &to_display, png_options);
  std::fprintf(stdout, "preview: %s (%d views of %s)\n", png.c_str(), views, a.positional.front().c_str());
  return 0;
}

int cmd_default(int argc, char** argv) {
  const Args a = parse(argc, argv, {"--out"});
  if (!a.positional.empty()) throw Usage("unexpected argument " + a.positional.front());
  const std::string out = need(a, "--out");
  const auto head = faceover::model::generate_generic_head();
  faceover::model::PackageInfo info;
  info.name = "faceover generic head";
  info.texture_colour_space = faceover::colour::ColourConfig::load(faceover::colour::kDefaultConfigUri).working_space();
  faceover::puppet::write_package_with_puppetry(out, head, info);
  std::fprintf(stdout, "default avatar: %s\n", out.c_str());
  return 0;
}

int cmd_photograph(int argc, char** argv) {
  const Args a = parse(argc, argv, {"--out"});
  if (a.positional.size() != 1) throw Usage("photograph takes one package folder");
  const std::filesystem::path out = need(a, "--out");
  const auto pkg = faceover::model::load_package(a.positional.front());
  const auto cfg = faceover::colour::ColourConfig::load(faceover::colour::kDefaultConfigUri);
  faceover::model::SyntheticPhotos p = faceover::model::photograph(pkg.head, {}, pkg.info.texture_colour_space);
  std::filesystem::create_directories(out);
  // Photos are stored as 8-bit sRGB, like camera JPEGs; the mark-up says so.
  const auto to_srgb = cfg.processor(pkg.info.texture_colour_space, "srgb_texture");
  for (auto [img, name] : {std::pair{&p.front, "front.png"}, std::pair{&p.side, "side.png"}}) {
    to_srgb.apply(img->pixels.data(), img->width_px, img->height_px, 4);
    faceover::colour::write_display_png(out / name, *img, nullptr);
  }
  p.markup.colour_space = "srgb_texture";
  p.markup.front.image = "front.png";
  p.markup.side.image = "side.png";
  faceover::model::save_markup(out / "markup.json", p.markup);
  std::fprintf(stdout, "photographs: %s/{front.png,side.png,markup.json}\n", out.string().c_str());
  return 0;
}

}  // namespace

int cmd_animate(int argc, char** argv) {
  const Args a = parse(argc, argv, {"--fap", "--timecode-sidecar", "--out", "--size", "--weights", "--deform", "--ocio-config", "--close-up",
                        "--close-up-mm"},
                       {"--png"});
  if (a.positional.size() != 1) throw Usage("animate takes one package folder");
  faceover::puppet::PlayerOptions o;
  if (auto size = opt(a, "--size")) {
    int w = 0, h = 0;
    char extra = 0;
    if (std::sscanf(size->c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w < 16 || h < 16 || w > 8192 || h > 8192)
      throw Usage("--size must be WIDTHxHEIGHT, each 16..8192 (e.g. 1280x720)");
    o.width_px = w;
    o.height_px = h;
  }
  if (auto m = opt(a, "--weights")) {
    const auto method = faceover::puppet::parse_weight_method(*m);
    if (!method) throw Usage("--weights must be smooth or barycentric");
    o.method = *method;
  }
  if (auto d = opt(a, "--deform")) {
    const auto path = faceover::puppet::parse_deform_path(*d);
    if (!path) throw Usage("--deform must be cpu or gpu");
    o.deform = *path;
  }
  if (auto s = opt(a, "--timecode-sidecar")) o.timecode_sidecar = *s;
  if (auto c = opt(a, "--ocio-config")) o.ocio_config = *c;
  o.write_png = a.flags.count("--png") > 0;
  if (auto c = opt(a, "--close-up")) o.close_up_fdp = *c;
  if (opt(a, "--close-up-mm")) {
    if (!o.close_up_fdp) throw Usage("--close-up-mm needs --close-up FDP");
    o.close_up_height_m = static_cast<float>(to_int(a, "--close-up-mm", 40, 2, 500)) / 1000.0f;
  }
  const std::filesystem::path fap = need(a, "--fap"), out = need(a, "--out");
  const auto pkg = faceover::model::load_package(a.positional.front());
  const auto frames = faceover::puppet::play_fap(pkg, fap, out, o);
  std::fprintf(stdout, "animate: %zu frame(s) %s .. %s in %s\n", frames.size(), frames.front().timecode.to_string().c_str(),
               frames.back().timecode.to_string().c_str(), out.c_str());
  return 0;
}

int main(int argc, char** argv) {
  try {
    if (argc < 2) throw Usage("missing command");
    const std::string cmd = argv[1];
    if (cmd == "build") return cmd_build(argc, argv);
    if (cmd == "preview") return cmd_preview(argc, argv);
    if (cmd == "default") return cmd_default(argc, argv);
    if (cmd == "photograph") return cmd_photograph(argc, argv);
    if (cmd == "animate") return cmd_animate(argc, argv);
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    throw Usage("unknown command " + cmd);
  } catch (const Usage& e) {
    std::fprintf(stderr, "faceover-avatar: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "faceover-avatar: %s\n", e.what());
    return 1;
  }
}
