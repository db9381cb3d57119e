// The instance behind the ABI: every avatar-layer parameter is validated in set_param
// with a reason; a missing or damaged avatar package is refused with the file and the
// reason and the instance keeps drawing the avatar it had; a valid package replaces it.
#include "instance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "chain_adapter.h"
#include "faceover/model/head.h"
#include "faceover/model/package.h"
#include "plugin_core_test_util.h"

using namespace faceover::plugin;
namespace fs = std::filesystem;

namespace {

faceover::test::LogSink g_log;
std::string last_log() { return g_log.last(); }
const VspHostApi kHost = faceover::test::host_api(g_log, "instance_test");

uint32_t index_of(const std::string& name) {
  for (uint32_t i = 0; i < kParamCount; ++i)
    if (name == param_table()[i].name) return i;
  ADD_FAILURE() << name;
  return 0;
}
VspParamValue str(const char* s) { return VspParamValue{sizeof(VspParamValue), VSP_PARAM_STRING, 0, 0, s}; }
VspParamValue num(const VspParamInfo& p, double v) {
  return VspParamValue{sizeof(VspParamValue), p.type, static_cast<int64_t>(v), v, nullptr};
}

struct Host {
  Instance inst;
  std::vector<float> pixels = std::vector<float>(256 * 144 * 4);
  uint64_t n = 0;
  explicit Host(const VspInstanceDesc& d) : inst(d) { set_host(&kHost); }
  ~Host() { set_host(nullptr); }
  VspResult set(const char* name, const char* v) {
    const VspParamValue value = str(v);
    return inst.set_param(index_of(name), value);
  }
  // One lockstep tick; the layer as the host reads it (transparent outside the window).
  std::vector<float> tick() {
    std::fill(pixels.begin(), pixels.end(), 0.0f);
    VspLayer layer{sizeof layer, VSP_PIX_RGBA32F, 256, 144, pixels.data(), 256 * 16, "lin_rec709", 0, 0, 256, 144};
    VspFaceFrame face{};
    face.struct_size = sizeof face;
    const VspTick t{sizeof(VspTick), 0, n, 0, VspTimecode{1, 0, 0, static_cast<uint8_t>(n % 25), 0, {0, 0, 0}, 25, 1}};
    ++n;
    EXPECT_EQ(inst.process(t, nullptr, layer, face), VSP_OK);
    return pixels;
  }
};

const VspInstanceDesc kDesc{sizeof(VspInstanceDesc), 256, 144, 25, 1, 0, VSP_PIX_RGBA32F, 1, 1};

}  // namespace

TEST(PluginInstance, EveryAvatarLayerParameterIsRangeCheckedWithItsName) {
  Host h(kDesc);
  for (const char* name : {"head_x", "head_y", "head_height", "head_yaw_deg", "head_pitch_deg", "head_roll_deg",
                           "follow_gain", "key_intensity", "key_azimuth_deg", "key_elevation_deg", "fill_intensity",
                           "ambient", "key_gain", "antialias"}) {
    const VspParamInfo& p = param_table()[index_of(name)];
    EXPECT_EQ(h.inst.set_param(index_of(name), num(p, p.max_value + 1)), VSP_ERR_OUT_OF_RANGE) << name;
    EXPECT_NE(last_log().find(name), std::string::npos) << last_log();
    EXPECT_EQ(h.inst.set_param(index_of(name), num(p, p.min_value - 1)), VSP_ERR_OUT_OF_RANGE) << name;
    EXPECT_EQ(h.inst.set_param(index_of(name), num(p, p.default_value)), VSP_OK) << name;
  }
  const VspParamInfo& follow = param_table()[index_of("follow")];
  EXPECT_EQ(h.inst.set_param(index_of("follow"), num(follow, 2)), VSP_ERR_OUT_OF_RANGE);
  EXPECT_EQ(h.set("layer_mode", "avatar+feedback"), VSP_OK);
  EXPECT_EQ(h.set("layer_mode", "avatar feedback"), VSP_ERR_OUT_OF_RANGE);
  EXPECT_NE(last_log().find("'avatar+feedback'"), std::string::npos) << "the refusal lists the modes";
}

TEST(PluginInstance, ABadAvatarPackageIsRefusedAndThePreviousAvatarKept) {
  Host h(kDesc);
  ASSERT_EQ(h.set("camera_sync", "lockstep"), VSP_OK);
  ASSERT_EQ(h.set("blink", ""), VSP_ERR_INVALID_ARG);  // a bool is not a string
  const VspParamValue off{sizeof(VspParamValue), VSP_PARAM_BOOL, 0, 0, nullptr};
  ASSERT_EQ(h.inst.set_param(index_of("blink"), off), VSP_OK);
  const VspParamValue still{sizeof(VspParamValue), VSP_PARAM_DOUBLE, 0, 0.0, nullptr};
  ASSERT_EQ(h.inst.set_param(index_of("idle_noise"), still), VSP_OK);  // a still avatar: ticks compare equal
  const std::vector<float> generic = h.tick();
  EXPECT_EQ(h.tick(), generic) << "a still avatar renders the same every tick";

  EXPECT_EQ(h.set("avatar", "/nonexistent/avatar"), VSP_ERR_IO);
  EXPECT_NE(last_log().find("/nonexistent/avatar"), std::string::npos) << last_log();

  // A package, and a damaged copy of it (its mesh cut short).
  const fs::path dir = fs::temp_directory_path() / ("faceover_instance_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  faceover::model::Head head = faceover::model::generate_generic_head({120, 256});
  for (size_t i = 0; i < head.texture.pixels.size(); i += 4) head.texture.pixels[i + 1] *= 0.25f;  // a greener-less skin
  faceover::model::write_package(dir / "good", head, {});
  fs::copy(dir / "good", dir / "bad");
  const fs::path mesh = dir / "bad" / "head.glb";
  fs::resize_file(mesh, fs::file_size(mesh) / 3);
  EXPECT_EQ(h.set("avatar", (dir / "bad").c_str()), VSP_ERR_IO);
  EXPECT_NE(last_log().find("head.glb"), std::string::npos) << "names the file: " << last_log();
  EXPECT_NE(last_log().find("keeping the current avatar"), std::string::npos) << last_log();
  EXPECT_EQ(h.tick(), generic) << "the instance still draws the avatar it had";

  EXPECT_EQ(h.set("avatar", (dir / "good").c_str()), VSP_OK) << last_log();
  const std::vector<float> replaced = h.tick();
  EXPECT_NE(replaced, generic) << "the new package is drawn from the next tick";
  double green_generic = 0, green_new = 0;
  for (size_t i = 0; i < generic.size(); i += 4) {
    green_generic += generic[i + 1];
    green_new += replaced[i + 1];
  }
  EXPECT_LT(green_new, 0.6 * green_generic) << "it is the tinted package";
  EXPECT_EQ(h.set("avatar", ""), VSP_OK) << "empty = back to the embedded generic head";
  fs::remove_all(dir);
}

TEST(PluginInstance, RefusesALayerFormatItCannotWrite) {
  VspInstanceDesc half = kDesc;
  half.layer_format = VSP_PIX_RGBA16F;
  EXPECT_EQ(requested_layer_format(half), VSP_PIX_RGBA16F);
  VspInstanceDesc bytes = kDesc;
  bytes.layer_format = VSP_PIX_RGBA8;
  EXPECT_EQ(requested_layer_format(bytes), 0u);
  VspInstanceDesc old = kDesc;
  old.struct_size = offsetof(VspInstanceDesc, layer_format);  // a 1.0 host
  old.layer_format = 12345;                                      // not part of its struct
  EXPECT_EQ(requested_layer_format(old), VSP_PIX_RGBA32F);
  // A half instance refuses a float layer (and says why) but keeps working.
  Instance inst(half);
  std::vector<float> px(256 * 144 * 4);
  VspLayer layer{sizeof layer, VSP_PIX_RGBA32F, 256, 144, px.data(), 256 * 16, "lin_rec709", 0, 0, 256, 144};
  VspFaceFrame face{};
  face.struct_size = sizeof face;
  const VspTick t{sizeof(VspTick), 0, 0, 0, VspTimecode{1, 0, 0, 0, 0, {0, 0, 0}, 25, 1}};
  set_host(&kHost);
  EXPECT_EQ(inst.process(t, nullptr, layer, face), VSP_ERR_UNSUPPORTED);
  EXPECT_NE(last_log().find("RGBA16F"), std::string::npos) << last_log();
  set_host(nullptr);
}

// Beyond the avatar layer: the layer made transparent and the record stamped before
// anything else, a layer of the wrong size refused, values judged when they are set,
// get_info, and a restart parameter rebuilding the pipeline (plugin_core_test_util.h).
namespace faceover::plugin {
namespace {

namespace fs = std::filesystem;
using faceover::test::TestLayer;
using faceover::test::tick25;

uint32_t param_named(const char* name) {
  for (uint32_t i = 0; i < kParamCount; ++i)
    if (std::string(name) == param_table()[i].name) return i;
  ADD_FAILURE() << "no parameter " << name;
  return kParamCount;
}

VspResult set_string(Instance& inst, const char* name, const char* value) {
  return inst.set_param(param_named(name), faceover::test::string_value(value));
}

// Fail transparent: before anything can fail the layer is made transparent — every pixel
// cleared for a 1.0 host, an empty data window for a 1.1 one — and the record is cleared
// and stamped with the tick's timecode.
TEST(PluginInstance, TheLayerIsTransparentAndTheRecordStampedBeforeAnythingElse) {
  faceover::test::HostForTest host;
  Instance inst(faceover::test::desc(64, 32));
  ASSERT_EQ(set_string(inst, "layer_mode", "transparent"), VSP_OK);
  TestLayer layer(64, 32, std::nanf(""));
  VspLayer l = layer.layer();
  l.struct_size = offsetof(VspLayer, data_x);  // a 1.0 host: no data window
  VspFaceFrame f = faceover::test::empty_face();
  f.tracked = 7;
  f.confidence = 3.0f;
  ASSERT_EQ(inst.process(tick25(13), nullptr, l, f), VSP_OK);
  for (float v : layer.pixels) ASSERT_EQ(v, 0.0f);
  EXPECT_EQ(f.struct_size, sizeof(VspFaceFrame));
  EXPECT_EQ(f.tracked, 0u);
  EXPECT_EQ(f.confidence, 0.0f);
  EXPECT_EQ(f.timecode.frames, 13);
  EXPECT_EQ(f.timecode.rate_num, 25u);

  TestLayer windowed(64, 32, std::nanf(""));
  VspLayer w = windowed.layer();  // a 1.1 host: the data window says what was written
  ASSERT_EQ(inst.process(tick25(14), nullptr, w, f), VSP_OK);
  EXPECT_EQ(w.data_width * w.data_height, 0u) << "nothing written, so an empty window";
}

TEST(PluginInstance, ALayerOfAnotherSizeIsRefusedWithAMessage) {
  faceover::test::HostForTest host;
  Instance inst(faceover::test::desc(64, 32));
  TestLayer wrong(32, 32);
  VspLayer l = wrong.layer();
  VspFaceFrame f = faceover::test::empty_face();
  EXPECT_EQ(inst.process(tick25(0), nullptr, l, f), VSP_ERR_UNSUPPORTED);
  EXPECT_TRUE(host.log.contains("64x32"));
  TestLayer right(64, 32);
  VspLayer r = right.layer();
  EXPECT_EQ(inst.process(tick25(0), nullptr, r, f), VSP_OK) << "and the instance keeps working";
}

// What can be judged when a value is set is refused then, and the previous value stays.
TEST(PluginInstance, BadValuesAreRefusedWhenSetAndTheOldOnesKept) {
  faceover::test::HostForTest host;
  Instance inst(faceover::test::desc(16, 16));
  EXPECT_EQ(set_string(inst, "camera", "usb:/dev/video0"), VSP_ERR_INVALID_ARG);
  EXPECT_TRUE(host.log.contains("usb:/dev/video0"));
  EXPECT_EQ(set_string(inst, "profile", "/nonexistent/actor.json"), VSP_ERR_IO);
  EXPECT_TRUE(host.log.contains("/nonexistent/actor.json"));
  EXPECT_EQ(set_string(inst, "camera_colourspace", "not_a_space"), VSP_ERR_INVALID_ARG);
  EXPECT_EQ(set_string(inst, "osc_target", "nowhere"), VSP_ERR_INVALID_ARG);
  EXPECT_EQ(inst.set_param(kParamCount, faceover::test::string_value("x")), VSP_ERR_INVALID_ARG);
  // None of them took: with the defaults in force the instance ticks without a camera.
  TestLayer layer(16, 16);
  VspLayer l = layer.layer();
  VspFaceFrame f = faceover::test::empty_face();
  EXPECT_EQ(inst.process(tick25(0), nullptr, l, f), VSP_OK);
  EXPECT_EQ(f.tracked, 0u);
}

TEST(PluginInstance, GetInfoBuildsThePipelineAndReportsTheChainsLatency) {
  faceover::test::HostForTest host;
  Instance inst(faceover::test::desc(16, 16));
  VspInstanceInfo info{sizeof(VspInstanceInfo), 0};
  ASSERT_EQ(inst.get_info(info), VSP_OK);
  EXPECT_GT(info.latency_frames, 0u);
  EXPECT_EQ(info.latency_frames, ChainAdapter(FrameRate{25, 1, false}, Settings::defaults()).latency_frames());
}

// A restart parameter (here fap_file) rebuilds the pipeline before the next tick: the old
// pipeline closes and writes its .fap file, the new one records into the new path.
TEST(PluginInstance, ARestartParameterRebuildsThePipelineBeforeTheNextTick) {
  faceover::test::HostForTest host;
  const fs::path dir = fs::temp_directory_path() / ("faceover_instance_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string first = (dir / "first.fap").string(), second = (dir / "second.fap").string();
  {
    Instance inst(faceover::test::desc(16, 16));
    ASSERT_EQ(set_string(inst, "fap_file", first.c_str()), VSP_OK);
    auto ticks = [&](uint64_t from, uint64_t count) {
      for (uint64_t n = from; n < from + count; ++n) {
        TestLayer layer(16, 16);
        VspLayer l = layer.layer();
        VspFaceFrame f = faceover::test::empty_face();
        ASSERT_EQ(inst.process(tick25(n), nullptr, l, f), VSP_OK);
      }
    };
    ticks(0, 5);
    EXPECT_FALSE(fs::exists(first));
    ASSERT_EQ(set_string(inst, "fap_file", second.c_str()), VSP_OK);
    EXPECT_FALSE(fs::exists(first)) << "nothing happens until the next tick";
    ticks(5, 3);
    EXPECT_TRUE(fs::exists(first)) << "the old pipeline closed";
    EXPECT_FALSE(fs::exists(second));
  }
  EXPECT_TRUE(fs::exists(second)) << "the instance closing closes its pipeline";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace faceover::plugin
