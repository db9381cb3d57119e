#include "faceover/host/sidecar.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "faceover/boundary/timecode.h"
#include "faceover/support/error.h"

using namespace faceover;
using namespace faceover::host;
namespace fs = std::filesystem;

namespace {

FrameRecord record(uint64_t tick, const std::string& tc) {
  FrameRecord r;
  r.tick_index = tick;
  r.timecode = Timecode::parse(tc, FrameRate::parse("29.97df"));
  r.face.struct_size = sizeof(VspFaceFrame);
  r.face.timecode = to_vsp(r.timecode);
  r.face.tracked = 1;
  r.face.confidence = 0.5f;
  r.face.latency_frames = 2;
  r.face.source_timestamp_ns = 123456789012345ull;
  r.face.fap_mask[0] = 1ull << 2;
  r.face.values[2] = 0.25f;
  r.face.values[3] = 9.0f;  // not in the mask: must not appear
  r.layer_composited = true;
  return r;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(HostSidecar, RecordHasTheDocumentedFields) {
  const auto j = nlohmann::json::parse(face_record_json(record(3, "00:01:00;02"), 999));
  EXPECT_EQ(j["tick"], 3);
  EXPECT_EQ(j["timecode"], "00:01:00;02");
  EXPECT_EQ(j["rate"], "29.97 DF");
  EXPECT_EQ(j["drop_frame"], true);
  EXPECT_EQ(j["host_time_ns"], 999);
  EXPECT_EQ(j["tracked"], true);
  EXPECT_DOUBLE_EQ(j["confidence"].get<double>(), 0.5);
  EXPECT_EQ(j["latency_frames"], 2);
  EXPECT_EQ(j["source_timestamp_ns"].get<uint64_t>(), 123456789012345ull);
  EXPECT_EQ(j["face_timecode"], "00:01:00;02");
  EXPECT_EQ(j["layer_composited"], true);
  EXPECT_EQ(j["output_dropped"], false);
  EXPECT_EQ(j["plugin_result"], "VSP_OK");
  ASSERT_EQ(j["faps"].size(), 1u);  // only present FAPs
  EXPECT_DOUBLE_EQ(j["faps"]["3"].get<double>(), 0.25);
  EXPECT_EQ(j["fapu"].size(), 5u);
}

TEST(HostSidecar, ADroppedOutputFrameIsFlaggedInItsLine) {
  FrameRecord r = record(4, "00:01:00;02");
  r.output_dropped = true;
  const auto j = nlohmann::json::parse(face_record_json(r, 1));
  EXPECT_EQ(j["output_dropped"], true);
  EXPECT_EQ(j["tick"], 4);  // still a whole record of the tick
}

TEST(HostSidecar, NonFiniteValuesStillMakeValidJson) {
  FrameRecord r = record(0, "00:00:00;00");
  r.face.confidence = std::nanf("");
  const std::string line = face_record_json(r, 0);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const auto j = nlohmann::json::parse(line);
  EXPECT_TRUE(j["confidence"].is_null());
}

TEST(HostSidecar, AppendsOneWholeLinePerRecordAndTruncatesOnReopen) {
  const fs::path p = fs::temp_directory_path() / ("vshost_sidecar_test_" + std::to_string(::getpid()) + ".jsonl");
  {
    FaceSidecar s(p);
    s.append(record(0, "00:00:59;29"), 1);
    // Every record is on disk as soon as append() returns: read it while still open.
    EXPECT_EQ(lines_of(p).size(), 1u);
    s.append(record(1, "00:01:00;02"), 2);
  }
  auto lines = lines_of(p);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(nlohmann::json::parse(lines[1])["timecode"], "00:01:00;02");
  {
    FaceSidecar s(p);  // a new run starts a new file
    s.append(record(0, "00:00:00;00"), 3);
  }
  lines = lines_of(p);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(nlohmann::json::parse(lines[0])["host_time_ns"], 3);
  fs::remove(p);
}

TEST(HostSidecar, UncreatableFileIsNamed) {
  try {
    FaceSidecar s("/nonexistent/dir/faces.jsonl");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/faces.jsonl"), std::string::npos);
  }
}
