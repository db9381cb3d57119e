#include "faceover/host/params.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "faceover/support/error.h"

using faceover::Error;
using namespace faceover::host;

namespace {

std::vector<ParamSpec> table() {
  std::vector<ParamSpec> t(4);
  t[0] = {0, VSP_PARAM_BOOL, "enabled", "Enabled", "On or off.", 0, 1, 1, "", 0};
  t[1] = {1, VSP_PARAM_INT, "count", "Count", "How many.", 1, 10, 3, "", 0};
  t[2] = {2, VSP_PARAM_DOUBLE, "gain", "Gain", "Scale, 0..2.", 0, 2, 1, "", VSP_PARAM_FLAG_RESTART};
  t[3] = {3, VSP_PARAM_STRING, "device", "Device", "Camera id.", 0, 0, 0, "Fake_1", 0};
  return t;
}

std::string error_of(const std::string& assignment) {
  const auto t = table();
  try {
    parse_param_assignment(t, assignment);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(HostParams, ParsesEveryType) {
  const auto t = table();
  const auto b = parse_param_assignment(t, "enabled=off");
  EXPECT_EQ(b.to_vsp().type, VSP_PARAM_BOOL);
  EXPECT_EQ(b.to_vsp().i, 0);
  EXPECT_EQ(parse_param_assignment(t, "enabled=TRUE").i, 1);
  const auto i = parse_param_assignment(t, "count=10");
  EXPECT_EQ(i.to_vsp().i, 10);
  const auto d = parse_param_assignment(t, "gain=1.5e0");
  EXPECT_DOUBLE_EQ(d.to_vsp().d, 1.5);
  const auto s = parse_param_assignment(t, "device=Aravis-Fake-GV01=x");  // only the first '=' splits
  EXPECT_STREQ(s.to_vsp().s, "Aravis-Fake-GV01=x");
  EXPECT_EQ(s.to_vsp().struct_size, sizeof(VspParamValue));
  EXPECT_EQ(s.spec->index, 3u);
}

TEST(HostParams, UnknownNameListsValidNames) {
  const std::string msg = error_of("gian=1");
  EXPECT_NE(msg.find("unknown parameter 'gian'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("valid names: enabled, count, gain, device"), std::string::npos) << msg;
}

TEST(HostParams, OutOfRangeNamesFieldAndRange) {
  std::string msg = error_of("count=11");
  EXPECT_NE(msg.find("parameter 'count' (int, [1, 10])"), std::string::npos) << msg;
  EXPECT_NE(msg.find("11 is outside the range [1, 10]"), std::string::npos) << msg;
  msg = error_of("gain=-0.5");
  EXPECT_NE(msg.find("parameter 'gain' (double, [0, 2])"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside the range"), std::string::npos) << msg;
}

TEST(HostParams, WrongTypeIsRefused) {
  EXPECT_NE(error_of("count=2.5").find("'2.5' is not an integer"), std::string::npos);
  EXPECT_NE(error_of("count=").find("is not an integer"), std::string::npos);
  EXPECT_NE(error_of("gain=abc").find("'abc' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of("gain=nan").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("enabled=maybe").find("'maybe' is not a bool"), std::string::npos);
  EXPECT_NE(error_of("count").find("expected name=value"), std::string::npos);
  EXPECT_NE(error_of("=3").find("expected name=value"), std::string::npos);
}

TEST(HostParams, TableListsNameTypeRangeDefaultAndHelp) {
  const std::string t = format_param_table(table());
  EXPECT_EQ(t.rfind("NAME", 0), 0u) << t;
  EXPECT_NE(t.find("count"), std::string::npos);
  EXPECT_NE(t.find("[1, 10]"), std::string::npos);
  EXPECT_NE(t.find("\"Fake_1\""), std::string::npos);
  EXPECT_NE(t.find("Scale, 0..2. [restart]"), std::string::npos);
  // One header row plus one row per parameter.
  EXPECT_EQ(std::count(t.begin(), t.end(), '\n'), 5);
}
