// The faceover-avatar CLI: default -> photograph-free build -> preview, exit codes.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <gtest/gtest.h>

#include "faceover/model/package.h"
#include "faceover/model/synthetic.h"
#include "faceover/model/texture.h"
#include "test_heads.h"

namespace faceover::model {
namespace {

const std::string kCli = std::string(FACEOVER_BINARY_DIR) + "/bin/faceover-avatar";

int run(const std::string& args, std::string* out = nullptr) {
  // One log per call and process: ctest runs these tests in parallel.
  static int calls = 0;
  const auto log = std::filesystem::temp_directory_path() /
                   ("faceover_avatar_cli_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".log");
  const int rc = std::system((kCli + " " + args + " > " + log.string() + " 2>&1").c_str());
  if (out) {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
  }
  std::filesystem::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(FaceoverAvatarCli, UsageErrorsExitTwo) {
  std::string out;
  EXPECT_EQ(run("", &out), 2);
  EXPECT_NE(out.find("usage"), std::string::npos);
  EXPECT_EQ(run("build --front a.jpg", &out), 2);
  EXPECT_NE(out.find("--side"), std::string::npos) << out;
  EXPECT_EQ(run("preview /tmp --png x.png --views 0", &out), 2);
  EXPECT_EQ(run("animate /tmp --fap x.fap --out y --deform vulkan", &out), 2);
  EXPECT_NE(out.find("--deform must be cpu or gpu"), std::string::npos) << out;
}

TEST(FaceoverAvatarCli, BuildsFromPhotoFilesThenPreviews) {
  const auto d = std::filesystem::temp_directory_path() / "faceover_cli_build";
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  // Photos as the operator would give them: 8-bit sRGB PNGs and a mark-up file.
  const SyntheticPhotos p = photograph(testing::deformed_head());
  const auto cfg = colour::ColourConfig::load(colour::kDefaultConfigUri);
  const auto to_srgb = cfg.processor(cfg.working_space(), "srgb_texture");
  for (const auto& [img, name] : {std::pair{&p.front, "front.png"}, std::pair{&p.side, "side.png"}}) {
    ImageRGBA enc = *img;
    to_srgb.apply(enc.pixels.data(), enc.width_px, enc.height_px, 4);
    cv::Mat m(enc.height_px, enc.width_px, CV_8UC3);
    for (int y = 0; y < enc.height_px; ++y)
      for (int x = 0; x < enc.width_px; ++x) {
        const glm::vec4 c = glm::clamp(render::to_vec4(enc.pixel(x, y)), 0.0f, 1.0f) * 255.0f + 0.5f;
        m.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uint8_t>(c.b), static_cast<uint8_t>(c.g), static_cast<uint8_t>(c.r));
      }
    cv::imwrite((d / name).string(), m);
  }
  Markup mk = p.markup;
  mk.colour_space = "srgb_texture";
  save_markup(d / "markup.json", mk);
  std::string out;
  ASSERT_EQ(run("build --front " + (d / "front.png").string() + " --side " + (d / "side.png").string() + " --markup " +
                    (d / "markup.json").string() + " --out " + (d / "avatar").string(),
                &out),
            0)
      << out;
  EXPECT_NE(out.find("conformed"), std::string::npos) << out;
  EXPECT_NE(out.find("texture"), std::string::npos) << out;
  const AvatarPackage pkg = load_package(d / "avatar");
  EXPECT_EQ(pkg.head.fdps.size(), 84u);
  ASSERT_EQ(run("preview " + (d / "avatar").string() + " --png " + (d / "sheet.png").string() + " --views 4 --tile 64", &out), 0) << out;
  const cv::Mat sheet = cv::imread((d / "sheet.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(sheet.cols, 256);
  EXPECT_EQ(sheet.rows, 64);
  // A bad mark-up fails with the file named and status 1.
  std::ofstream(d / "bad.json") << "{\"format\": \"faceover-markup\", \"version\": 1}";
  EXPECT_EQ(run("build --front " + (d / "front.png").string() + " --side " + (d / "side.png").string() + " --markup " +
                    (d / "bad.json").string() + " --out " + (d / "bad").string(),
                &out),
            1);
  EXPECT_NE(out.find("bad.json"), std::string::npos) << out;
  std::filesystem::remove_all(d);
}

TEST(FaceoverAvatarCli, WritesTheDefaultAvatar) {
  const auto d = std::filesystem::temp_directory_path() / "faceover_cli_default";
  std::filesystem::remove_all(d);
  std::string out;
  ASSERT_EQ(run("default --out " + d.string(), &out), 0) << out;
  EXPECT_EQ(load_package(d).head.fdps.size(), 84u);
  std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace faceover::model
