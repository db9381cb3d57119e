// CameraHealth on its own, with the clock in the test's hands: what the operator reads in
// the log and in each face record's camera fields (ABI 1.1) when a camera opens, is lost,
// comes back, drops frames or cannot be opened, and the one OnAir rule for pictures.
// (faults_test.cpp shows the same through the real plugin and a real GigE camera.)
#include "camera_health.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstddef>
#include <cstring>

#include "faceover/capture/capture_thread.h"
#include "plugin_core_test_util.h"

using namespace std::chrono_literals;
using faceover::capture::CaptureStats;
using faceover::plugin::CameraHealth;
using faceover::plugin::OnAir;
using faceover::plugin::SteadyClock;

namespace {

const std::string kSpec = "gige:Fake-1?fps=25";

VspFaceFrame record(const CameraHealth& h, SteadyClock::time_point now) {
  VspFaceFrame f = faceover::test::empty_face();
  h.fill(f, now);
  return f;
}

CaptureStats with_losses(uint64_t losses, uint64_t reconnects) {
  CaptureStats s;
  s.source.losses = losses;
  s.source.reconnects = reconnects;
  return s;
}

}  // namespace

TEST(PluginCameraHealth, NoSpecMeansNoCameraAndASpecIsLostUntilItOpens) {
  CameraHealth h;
  h.rebind("");
  EXPECT_EQ(h.state(), VSP_CAMERA_NONE);
  EXPECT_EQ(record(h, SteadyClock::now()).camera_state, VSP_CAMERA_NONE);
  h.rebind(kSpec);
  EXPECT_EQ(h.state(), VSP_CAMERA_LOST) << "being opened reads as 'lost; reopening'";
  h.observe_opened(25);
  EXPECT_EQ(h.state(), VSP_CAMERA_STREAMING);
}

TEST(PluginCameraHealth, ALossAndItsReturnAreLoggedOnceEachWithTheTimeGoneAndTheFramesMissed) {
  faceover::test::HostForTest host;
  CameraHealth h;
  h.rebind(kSpec);
  h.observe_opened(25);
  const auto t0 = SteadyClock::now();
  h.observe_frame(t0);

  h.observe_capture(with_losses(1, 0), t0 + 1s);
  h.observe_capture(with_losses(1, 0), t0 + 1500ms);  // the same loss seen again: no new line
  EXPECT_EQ(host.log.count("' lost (loss 1): no frame for 1.0 s"), 1u) << host.log.text();
  EXPECT_TRUE(host.log.contains("camera '" + kSpec + "'")) << "the line names the spec\n" << host.log.text();

  // While it is gone the record says so and counts what the loss has cost so far:
  // 2 s at 25 fps is 50 frame times, the 49 between the last frame and now.
  VspFaceFrame f = record(h, t0 + 2s);
  EXPECT_EQ(f.camera_state, VSP_CAMERA_LOST);
  EXPECT_EQ(f.camera_loss_count, 1u);
  EXPECT_EQ(f.camera_frames_missed, 49u);

  h.observe_capture(with_losses(1, 1), t0 + 3s);
  h.observe_capture(with_losses(1, 1), t0 + 3200ms);
  EXPECT_EQ(host.log.count("' reconnected after 3.0 s lost, 74 frames missed (loss 1)"), 1u) << host.log.text();
  f = record(h, t0 + 10s);
  EXPECT_EQ(f.camera_state, VSP_CAMERA_STREAMING);
  EXPECT_EQ(f.camera_loss_count, 1u);
  EXPECT_EQ(f.camera_frames_missed, 74u) << "a finished loss no longer grows";
}

TEST(PluginCameraHealth, TransportGapsAndDropsAccumulateAcrossCaptureThreads) {
  CameraHealth h;
  h.rebind(kSpec);
  h.observe_opened(25);
  CaptureStats s;
  s.source.frames_missing = 3;
  s.source.frames_incomplete = 2;
  s.dropped = 4;
  s.source.frames_skipped = 1;
  const auto now = SteadyClock::now();
  h.observe_capture(s, now);
  h.observe_capture(s, now);  // cumulative counters: seeing them twice adds nothing
  VspFaceFrame f = record(h, now);
  EXPECT_EQ(f.camera_frames_missed, 5u);
  EXPECT_EQ(f.camera_frames_dropped, 5u);

  // A new capture thread (the camera reopened) starts its counters from zero; the
  // record's totals carry on from where they were.
  h.observe_opened(25);
  CaptureStats again;
  again.source.frames_missing = 1;
  again.dropped = 2;
  h.observe_capture(again, now);
  f = record(h, now);
  EXPECT_EQ(f.camera_frames_missed, 6u);
  EXPECT_EQ(f.camera_frames_dropped, 7u);
}

TEST(PluginCameraHealth, AFailureIsLoggedOncePerDistinctReason) {
  faceover::test::HostForTest host;
  CameraHealth h;
  h.rebind("file:/nonexistent/take1.mp4");
  h.observe_failed("file:/nonexistent/take1.mp4: cannot open");
  h.observe_failed("file:/nonexistent/take1.mp4: cannot open");
  EXPECT_EQ(h.state(), VSP_CAMERA_FAILED);
  EXPECT_EQ(host.log.count("cannot open"), 1u) << host.log.text();
  h.observe_failed("file:/nonexistent/take1.mp4: permission denied");
  EXPECT_EQ(host.log.count("permission denied"), 1u) << host.log.text();
  h.observe_ended();
  EXPECT_EQ(h.state(), VSP_CAMERA_ENDED);
}

TEST(PluginCameraHealth, AnAbi10RecordIsFilledOnlyUpToItsSize) {
  CameraHealth h;
  h.rebind(kSpec);
  h.observe_opened(25);
  VspFaceFrame f;
  std::memset(&f, 0xAB, sizeof f);
  f.struct_size = offsetof(VspFaceFrame, camera_state);  // a 1.0 host's record ends here
  h.fill(f, SteadyClock::now());
  const auto* tail = reinterpret_cast<const unsigned char*>(&f) + offsetof(VspFaceFrame, camera_state);
  for (size_t i = 0; i < sizeof f - offsetof(VspFaceFrame, camera_state); ++i)
    ASSERT_EQ(tail[i], 0xAB) << "byte " << i << " past a 1.0 record was written";
}

TEST(PluginCameraHealth, OnlyAStreamingCamerasRecentPictureMayStayOnAir) {
  EXPECT_TRUE(OnAir::camera_picture_may_show(VSP_CAMERA_STREAMING, 0ms));
  EXPECT_TRUE(OnAir::camera_picture_may_show(VSP_CAMERA_STREAMING, OnAir::kMaxPictureAge));
  EXPECT_FALSE(OnAir::camera_picture_may_show(VSP_CAMERA_STREAMING, OnAir::kMaxPictureAge + 1ms));
  for (uint32_t state : {VSP_CAMERA_NONE, VSP_CAMERA_LOST, VSP_CAMERA_ENDED, VSP_CAMERA_FAILED})
    EXPECT_FALSE(OnAir::camera_picture_may_show(state, 0ms)) << "state " << state;
}
