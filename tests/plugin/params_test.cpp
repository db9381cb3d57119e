#include "params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

using namespace faceover::plugin;

namespace {
VspParamValue str(const char* s) { return VspParamValue{sizeof(VspParamValue), VSP_PARAM_STRING, 0, 0, s}; }
VspParamValue dbl(double d) { return VspParamValue{sizeof(VspParamValue), VSP_PARAM_DOUBLE, 0, d, nullptr}; }
VspParamValue boolean(int64_t i) { return VspParamValue{sizeof(VspParamValue), VSP_PARAM_BOOL, i, 0, nullptr}; }
uint32_t index_of(const std::string& name) {
  for (uint32_t i = 0; i < kParamCount; ++i)
    if (name == param_table()[i].name) return i;
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}
}  // namespace

TEST(PluginParams, TableIsWellFormed) {
  std::set<std::string> names;
  for (uint32_t i = 0; i < kParamCount; ++i) {
    const VspParamInfo& p = param_table()[i];
    EXPECT_EQ(p.struct_size, sizeof(VspParamInfo));
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate " << p.name;
    EXPECT_NE(p.type, 0u);
    EXPECT_GT(std::string(p.help).size(), 10u) << p.name;
    if (p.type != VSP_PARAM_STRING) {
      EXPECT_LE(p.min_value, p.default_value) << p.name;
      EXPECT_LE(p.default_value, p.max_value) << p.name;
    }
    for (char c : std::string(p.name)) EXPECT_TRUE(std::islower(c) || c == '_' || std::isdigit(c)) << p.name;
  }
}

TEST(PluginParams, DefaultsComeFromTheTable) {
  const Settings s = Settings::defaults();
  EXPECT_EQ(s.camera_sync, "live");
  EXPECT_EQ(s.layer_mode, param_table()[index_of("layer_mode")].default_string);
  EXPECT_DOUBLE_EQ(s.loss_hold_s, param_table()[index_of("loss_hold_s")].default_value);
  EXPECT_TRUE(s.blink);
}

TEST(PluginParams, AppliesValidValues) {
  Settings s = Settings::defaults();
  std::string err;
  EXPECT_EQ(apply_param(s, index_of("camera"), str("file:/tmp/x.mp4"), err), VSP_OK);
  EXPECT_EQ(s.camera, "file:/tmp/x.mp4");
  EXPECT_EQ(apply_param(s, index_of("overlay_opacity"), dbl(0.25), err), VSP_OK);
  EXPECT_DOUBLE_EQ(s.overlay_opacity, 0.25);
  EXPECT_EQ(apply_param(s, index_of("blink"), boolean(0), err), VSP_OK);
  EXPECT_FALSE(s.blink);
  EXPECT_EQ(apply_param(s, index_of("camera_sync"), str("lockstep"), err), VSP_OK);
  EXPECT_EQ(s.camera_sync, "lockstep");
}

TEST(PluginParams, RefusesBadValuesWithReasons) {
  Settings s = Settings::defaults();
  const Settings before = s;
  std::string err;
  EXPECT_EQ(apply_param(s, index_of("overlay_opacity"), dbl(1.5), err), VSP_ERR_OUT_OF_RANGE);
  EXPECT_NE(err.find("overlay_opacity"), std::string::npos) << err;
  EXPECT_EQ(apply_param(s, index_of("overlay_opacity"), dbl(std::nan("")), err), VSP_ERR_OUT_OF_RANGE);
  EXPECT_EQ(apply_param(s, index_of("overlay_opacity"), str("1"), err), VSP_ERR_INVALID_ARG);
  EXPECT_EQ(apply_param(s, index_of("blink"), boolean(2), err), VSP_ERR_OUT_OF_RANGE);
  EXPECT_EQ(apply_param(s, index_of("layer_mode"), str("hologram"), err), VSP_ERR_OUT_OF_RANGE);
  EXPECT_NE(err.find("'feedback'"), std::string::npos) << err;
  EXPECT_EQ(apply_param(s, kParamCount, dbl(0), err), VSP_ERR_INVALID_ARG);
  VspParamValue tiny = str("x");
  tiny.struct_size = 4;
  EXPECT_EQ(apply_param(s, index_of("camera"), tiny, err), VSP_ERR_INVALID_ARG);
  VspParamValue null_string = str(nullptr);
  EXPECT_EQ(apply_param(s, index_of("camera"), null_string, err), VSP_ERR_INVALID_ARG);
  EXPECT_EQ(s.overlay_opacity, before.overlay_opacity);
  EXPECT_EQ(s.layer_mode, before.layer_mode);
}
