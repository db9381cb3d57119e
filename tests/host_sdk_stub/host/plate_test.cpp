#include "faceover/host/plate.h"

#include <gtest/gtest.h>

#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfRgbaFile.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "faceover/support/error.h"

using faceover::Error;
using faceover::colour::ColourConfig;
using namespace faceover::host;
namespace fs = std::filesystem;

namespace {

// IEC 61966-2-1 decoding, written out here as the independent truth for OCIO.
double srgb_to_linear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vshost_plate_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const ColourConfig& config() {
  static const ColourConfig c = ColourConfig::load(faceover::colour::kDefaultConfigUri);
  return c;
}

std::string error_of(const PlateSpec& spec) {
  try {
    open_plate(spec, config(), "lin_rec709");
  } catch (const Error& e) {
    return e.what();
  }
  return "(opened)";
}

}  // namespace

TEST(HostPlate, GeneratedGradientIsNeutralAndOpaque) {
  auto plate = open_plate({}, config(), "lin_rec709");
  EXPECT_EQ(plate->kind(), PlateKind::generated);
  EXPECT_EQ(plate->native_width_px(), 1280);
  EXPECT_EQ(plate->native_height_px(), 720);
  const ImageRGBA& f = plate->next(64, 40);
  ASSERT_EQ(f.width_px, 64);
  for (int y = 0; y < 40; ++y) {
    const float* p = f.at(10, y);
    EXPECT_FLOAT_EQ(p[0], p[1]);
    EXPECT_FLOAT_EQ(p[1], p[2]);
    EXPECT_GE(p[0], 0.049f);
    EXPECT_LE(p[0], 0.181f);
    EXPECT_FLOAT_EQ(p[3], 1.0f);
  }
  EXPECT_LT(f.at(0, 0)[0], f.at(0, 27)[0]);  // the wall brightens towards the floor line
}

TEST(HostPlate, PngStillIsDecodedFromSrgbIntoTheWorkingSpace) {
  const fs::path d = temp_dir("png");
  cv::Mat img(2, 4, CV_8UC3, cv::Scalar(128, 128, 128));
  img.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 255);  // BGR: pure red
  ASSERT_TRUE(cv::imwrite((d / "p.png").string(), img));
  auto plate = open_plate({(d / "p.png").string(), std::nullopt}, config(), "lin_rec709");
  EXPECT_EQ(plate->kind(), PlateKind::image_still);
  EXPECT_EQ(plate->colourspace(), "srgb_texture");
  const ImageRGBA& f = plate->next(4, 2);
  EXPECT_NEAR(f.at(1, 1)[0], srgb_to_linear(128 / 255.0), 1e-4);
  EXPECT_NEAR(f.at(1, 1)[2], srgb_to_linear(128 / 255.0), 1e-4);
  EXPECT_NEAR(f.at(0, 0)[0], 1.0, 1e-4);
  EXPECT_NEAR(f.at(0, 0)[1], 0.0, 1e-5);
  EXPECT_FLOAT_EQ(f.at(0, 0)[3], 1.0f);
  fs::remove_all(d);
}

TEST(HostPlate, SixteenBitPngKeepsItsPrecision) {
  const fs::path d = temp_dir("png16");
  cv::Mat img(2, 2, CV_16UC3, cv::Scalar(1000, 1000, 1000));
  ASSERT_TRUE(cv::imwrite((d / "p.png").string(), img));
  auto plate = open_plate({(d / "p.png").string(), std::string("lin_rec709")}, config(), "lin_rec709");
  EXPECT_NEAR(plate->next(2, 2).at(0, 0)[1], 1000 / 65535.0, 1e-6);
  fs::remove_all(d);
}

TEST(HostPlate, ExrStillIsReadAsSceneLinear) {
  const fs::path d = temp_dir("exr");
  {
    Imf::Array2D<Imf::Rgba> px(2, 3);
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 3; ++x) px[y][x] = Imf::Rgba(0.18f, 2.5f, 0.0f, 0.5f);
    }
    Imf::RgbaOutputFile out((d / "p.exr").c_str(), 3, 2, Imf::WRITE_RGBA);
    out.setFrameBuffer(&px[0][0], 1, 3);
    out.writePixels(2);
  }
  auto plate = open_plate({(d / "p.exr").string(), std::nullopt}, config(), "lin_rec709");
  EXPECT_EQ(plate->kind(), PlateKind::exr_still);
  EXPECT_EQ(plate->colourspace(), "lin_rec709");
  const ImageRGBA& f = plate->next(3, 2);
  EXPECT_NEAR(f.at(2, 1)[0], 0.18f, 1e-3);
  EXPECT_NEAR(f.at(2, 1)[1], 2.5f, 1e-3);  // above 1: scene-linear, not clamped
  EXPECT_FLOAT_EQ(f.at(2, 1)[3], 1.0f);     // plates are opaque
  fs::remove_all(d);
}

TEST(HostPlate, ImageSequenceAdvancesAndLoops) {
  const fs::path d = temp_dir("seq");
  for (int i = 1; i <= 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "s_%03d.png", i);
    ASSERT_TRUE(cv::imwrite((d / name).string(), cv::Mat(2, 2, CV_8UC3, cv::Scalar::all(10.0 * i))));
  }
  auto plate = open_plate({(d / "s_%03d.png").string(), std::string("lin_rec709")}, config(), "lin_rec709");
  EXPECT_EQ(plate->kind(), PlateKind::image_sequence);
  const float expected[] = {10, 20, 30, 10};
  for (float e : expected) EXPECT_NEAR(plate->next(2, 2).at(1, 1)[0], e / 255.0f, 1e-6);
  fs::remove_all(d);
}

TEST(HostPlate, VideoAdvancesAndLoops) {
  const fs::path d = temp_dir("video");
  const std::string path = (d / "v.avi").string();
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(16, 16));
    ASSERT_TRUE(w.isOpened());
    for (int v : {50, 150, 250}) w.write(cv::Mat(16, 16, CV_8UC3, cv::Scalar::all(v)));
  }
  auto plate = open_plate({path, std::string("lin_rec709")}, config(), "lin_rec709");
  EXPECT_EQ(plate->kind(), PlateKind::video);
  EXPECT_EQ(plate->native_width_px(), 16);
  const int expected[] = {50, 150, 250, 50};
  for (int e : expected) EXPECT_NEAR(plate->next(16, 16).at(8, 8)[1], e / 255.0, 4 / 255.0);  // JPEG: lossy
  fs::remove_all(d);
}

TEST(HostPlate, IsResizedToTheOutputSize) {
  const fs::path d = temp_dir("resize");
  ASSERT_TRUE(cv::imwrite((d / "p.png").string(), cv::Mat(2, 4, CV_8UC3, cv::Scalar::all(200))));
  auto plate = open_plate({(d / "p.png").string(), std::string("lin_rec709")}, config(), "lin_rec709");
  const ImageRGBA& f = plate->next(8, 6);
  EXPECT_EQ(f.width_px, 8);
  EXPECT_EQ(f.height_px, 6);
  EXPECT_NEAR(f.at(7, 5)[0], 200 / 255.0, 1e-5);
  fs::remove_all(d);
}

TEST(HostPlate, BadInputsAreNamed) {
  const fs::path d = temp_dir("bad");
  std::ofstream(d / "junk.png") << "definitely not a PNG";
  std::string msg = error_of({(d / "junk.png").string(), std::nullopt});
  EXPECT_NE(msg.find("junk.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("neither an image nor a video"), std::string::npos) << msg;
  msg = error_of({(d / "missing.png").string(), std::nullopt});
  EXPECT_NE(msg.find("missing.png': no such file"), std::string::npos) << msg;
  msg = error_of({(d / "junk.exr").string(), std::nullopt});
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
  std::ofstream(d / "junk.exr") << "not an EXR";
  msg = error_of({(d / "junk.exr").string(), std::nullopt});
  EXPECT_NE(msg.find("junk.exr': cannot read as OpenEXR"), std::string::npos) << msg;
  msg = error_of({(d / "s_%s.png").string(), std::nullopt});
  EXPECT_NE(msg.find("exactly one %d"), std::string::npos) << msg;
  msg = error_of({(d / "none_%04d.png").string(), std::nullopt});
  EXPECT_NE(msg.find("no file of the sequence exists"), std::string::npos) << msg;
  fs::remove_all(d);
}

TEST(HostPlate, UnknownColourSpaceListsTheValidOnes) {
  const std::string msg = error_of({std::nullopt, std::string("srgb_txture")});
  EXPECT_NE(msg.find("srgb_txture"), std::string::npos) << msg;
  EXPECT_NE(msg.find("srgb_texture"), std::string::npos) << msg;
}
