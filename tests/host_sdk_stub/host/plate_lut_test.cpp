#include "faceover/host/plate_lut.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "faceover/support/error.h"

using namespace faceover;
using namespace faceover::host;

namespace {

const colour::ColourConfig& config() {
  static const colour::ColourConfig c = colour::ColourConfig::load(colour::kDefaultConfigUri);
  return c;
}

// A random BGR frame of codes.
template <typename Code>
std::vector<Code> random_codes(int n, int channels, int max_code) {
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> v(0, max_code);
  std::vector<Code> px(static_cast<size_t>(n) * channels);
  for (auto& x : px) x = static_cast<Code>(v(rng));
  return px;
}

// OCIO's CPU processor on the same codes as floats (OpenCV's BGR order → RGB).
template <typename Code>
std::vector<float> cpu_reference(const colour::Processor& p, const std::vector<Code>& codes, int n, int channels,
                                 float scale) {
  std::vector<float> f(static_cast<size_t>(n) * 4, 1.0f);
  for (int i = 0; i < n; ++i) {
    const Code* s = codes.data() + static_cast<size_t>(i) * channels;
    f[i * 4 + 0] = static_cast<float>(s[channels == 1 ? 0 : 2]) * scale;
    f[i * 4 + 1] = static_cast<float>(s[channels == 1 ? 0 : 1]) * scale;
    f[i * 4 + 2] = static_cast<float>(s[0]) * scale;
  }
  p.apply(f.data(), n, 1, 4);
  return f;
}

// Half precision: 2^-11 relative, 2^-24 absolute near 0.
float half_tolerance(float v) { return std::max(std::ldexp(std::abs(v), -11), std::ldexp(1.0f, -24)); }

template <typename Code>
float worst_vs_cpu(const std::string& src, const std::string& dst, int bits, int channels, bool expect_baked) {
  const colour::Processor p = config().processor(src, dst);
  const PlateLut lut(p, bits);
  EXPECT_EQ(lut.baked(), expect_baked) << src << " -> " << dst << ": " << lut.why_not_baked();
  const int w = 97, h = 31, n = w * h;
  const auto codes = random_codes<Code>(n, channels, (1 << bits) - 1);
  ImageRGBA out;
  lut.apply(codes.data(), w, h, channels, static_cast<size_t>(w) * channels * sizeof(Code), out);
  EXPECT_EQ(out.width_px, w);
  EXPECT_EQ(out.height_px, h);
  const auto want = cpu_reference(p, codes, n, channels, 1.0f / static_cast<float>((1 << bits) - 1));
  float worst = 0;
  for (int i = 0; i < n * 4; ++i) {
    const float d = std::abs(out.pixels[i] - (i % 4 == 3 ? 1.0f : want[i]));
    EXPECT_LE(d, half_tolerance(want[i])) << src << " -> " << dst << " value " << i;
    worst = std::max(worst, d);
  }
  return worst;
}

}  // namespace

// The default plate path: an sRGB curve per channel, baked exactly.
TEST(HostPlateLut, SrgbToLinearIsPerChannelAndExact) {
  EXPECT_EQ(worst_vs_cpu<uint8_t>("srgb_texture", "lin_rec709", 8, 3, true), 0.0f);
  EXPECT_EQ(worst_vs_cpu<uint8_t>("rec709_camera", "lin_rec709", 8, 4, true), 0.0f);
  EXPECT_EQ(worst_vs_cpu<uint8_t>("srgb_texture", "lin_rec709", 8, 1, true), 0.0f);  // grey
}

// A curve then a gamut matrix (sRGB into an ACEScg working space): baked as a sum of
// three per-channel rows, within half precision of the CPU processor.
TEST(HostPlateLut, CurveThenMatrixIsBakedWithinHalfPrecision) {
  const float worst = worst_vs_cpu<uint8_t>("srgb_texture", "acescg", 8, 3, true);
  EXPECT_LT(worst, 1e-5f);
  const PlateLut lut(config().processor("srgb_texture", "acescg"), 8);
  EXPECT_TRUE(lut.baked()) << lut.why_not_baked();
  // The rows add in the processor's own order, so here the table is even bit-exact;
  // the check that gates it allows half precision.
  EXPECT_LT(lut.max_probe_error(), 1e-5f);
}

TEST(HostPlateLut, SixteenBitCodes) {
  EXPECT_EQ(worst_vs_cpu<uint16_t>("srgb_texture", "lin_rec709", 16, 3, true), 0.0f);
  EXPECT_LT(worst_vs_cpu<uint16_t>("srgb_texture", "acescg", 16, 3, true), 1e-5f);
}

// A matrix then a curve mixes channels non-additively: no table, the CPU processor runs,
// and the result is still the processor's.
TEST(HostPlateLut, ATransformThatIsNotCurveThenMatrixFallsBackToTheProcessor) {
  const auto dir = std::filesystem::temp_directory_path() / ("plate_lut_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "mixing.ocio";
  {
    std::ofstream f(path);
    f << colour::ColourConfig::default_config_text() << R"(
  - !<ColorSpace>
    name: mixed_then_curved
    family: input
    bitdepth: 8ui
    isdata: false
    to_scene_reference: !<GroupTransform>
      children:
        - !<MatrixTransform> {matrix: [0.6, 0.3, 0.1, 0, 0.2, 0.7, 0.1, 0, 0.1, 0.2, 0.7, 0, 0, 0, 0, 1]}
        - !<ExponentTransform> {value: 2.2}
)";
  }
  const colour::ColourConfig c = colour::ColourConfig::load(path.string());
  const colour::Processor p = c.processor("mixed_then_curved", "lin_rec709");
  const PlateLut lut(p, 8);
  EXPECT_FALSE(lut.baked());
  EXPECT_NE(lut.why_not_baked().find("not a per-channel curve and a matrix"), std::string::npos) << lut.why_not_baked();
  const int n = 50;
  const auto codes = random_codes<uint8_t>(n, 3, 255);
  ImageRGBA out;
  lut.apply(codes.data(), n, 1, 3, static_cast<size_t>(n) * 3, out);
  const auto want = cpu_reference(p, codes, n, 3, 1.0f / 255.0f);
  for (int i = 0; i < n * 4; ++i) EXPECT_FLOAT_EQ(out.pixels[i], i % 4 == 3 ? 1.0f : want[i]) << i;
  std::filesystem::remove_all(dir);
}

TEST(HostPlateLut, BadBitsAndChannelsAreRefused) {
  EXPECT_THROW(PlateLut(config().processor("srgb_texture", "lin_rec709"), 10), Error);
  const PlateLut lut(config().processor("srgb_texture", "lin_rec709"), 8);
  const uint8_t two[4] = {1, 2, 3, 4};
  ImageRGBA out;
  try {
    lut.apply(two, 2, 1, 2, 4, out);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("2 channel(s)"), std::string::npos) << e.what();
  }
}
