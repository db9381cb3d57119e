#include "faceover/capture/capture_thread.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <thread>

#include <opencv2/videoio.hpp>

#include "faceover/support/error.h"

namespace faceover::capture {
namespace {

using namespace std::chrono_literals;

// A source that produces `count` numbered frames as fast as it is read, then ends; or,
// with `dead`, never produces anything (a camera that stopped); or throws at frame
// `throw_at`.
class ScriptedSource final : public Source {
 public:
  explicit ScriptedSource(uint64_t count, bool dead = false, uint64_t throw_at = UINT64_MAX)
      : count_(count), dead_(dead), throw_at_(throw_at) {}
  std::optional<Frame> read(std::chrono::milliseconds timeout) override {
    if (dead_) {
      std::this_thread::sleep_for(timeout);
      return std::nullopt;
    }
    if (next_ == throw_at_) throw Error("scripted: frame " + std::to_string(next_) + " is corrupt");
    if (next_ >= count_) return std::nullopt;
    Frame frame;
    frame.bgr = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(static_cast<double>(next_ % 256)));
    frame.source_format = PixelFormat::Bgr8;
    frame.sequence = next_++;
    frame.status = FrameStatus::Ok;
    return frame;
  }
  bool end_of_stream() const override { return !dead_ && next_ >= count_; }
  SourceState state() const override { return end_of_stream() ? SourceState::Ended : SourceState::Streaming; }
  SourceCounters counters() const override {
    SourceCounters c;
    c.frames_delivered = next_;
    return c;
  }
  SourceInfo info() const override { return {"scripted", PixelFormat::Bgr8, 4, 4, 0.0}; }
  void reconfigure(const StreamSettings&) override {}

 private:
  uint64_t count_;
  bool dead_;
  uint64_t throw_at_;
  uint64_t next_ = 0;
};

void wait_until_finished(const CaptureThread& capture) {
  for (int i = 0; i < 2000; ++i) {
    const CaptureState state = capture.stats().state;
    if (state == CaptureState::Ended || state == CaptureState::Failed) return;
    std::this_thread::sleep_for(1ms);
  }
}

TEST(CaptureThread, NewestFrameWinsAndDropsAreCounted) {
  CaptureThread capture(std::make_unique<ScriptedSource>(500));
  capture.start();
  wait_until_finished(capture);  // the consumer takes nothing meanwhile
  const auto frame = capture.take_latest();
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(frame->sequence, 499u);
  const CaptureStats stats = capture.stats();
  EXPECT_EQ(stats.state, CaptureState::Ended);
  EXPECT_EQ(stats.captured, 500u);
  EXPECT_EQ(stats.dropped, 499u);
  EXPECT_EQ(stats.delivered, 1u);
  EXPECT_FALSE(capture.take_latest().has_value()) << "a frame is handed out once";
}

TEST(CaptureThread, LosslessModeDeliversEveryFrameInOrder) {
  CaptureOptions options;
  options.lossless = true;
  CaptureThread capture(std::make_unique<ScriptedSource>(300), options);
  capture.start();
  uint64_t expected = 0;
  while (auto frame = capture.wait_latest(1000ms)) {
    ASSERT_EQ(frame->sequence, expected);
    ++expected;
  }
  EXPECT_EQ(expected, 300u);
  EXPECT_EQ(capture.stats().dropped, 0u);
  EXPECT_EQ(capture.stats().delivered, 300u);
}

TEST(CaptureThread, DeadCameraNeverBlocksTheConsumer) {
  CaptureOptions options;
  options.read_timeout = 200ms;
  CaptureThread capture(std::make_unique<ScriptedSource>(0, /*dead=*/true), options);
  capture.start();
  for (int i = 0; i < 100; ++i) {
    const auto before = std::chrono::steady_clock::now();
    EXPECT_FALSE(capture.take_latest().has_value());
    EXPECT_LT(std::chrono::steady_clock::now() - before, 50ms) << "take_latest waited for the camera";
    std::this_thread::sleep_for(3ms);  // long enough for the capture thread to sit in read()
  }
  EXPECT_EQ(capture.stats().captured, 0u);
  capture.stop();
  EXPECT_EQ(capture.stats().state, CaptureState::Idle);
}

TEST(CaptureThread, ReadFailureEndsInFailedWithTheMessage) {
  CaptureThread capture(std::make_unique<ScriptedSource>(100, false, 7));
  capture.start();
  wait_until_finished(capture);
  const CaptureStats stats = capture.stats();
  EXPECT_EQ(stats.state, CaptureState::Failed);
  EXPECT_NE(stats.last_error.find("frame 7 is corrupt"), std::string::npos) << stats.last_error;
  EXPECT_EQ(stats.captured, 7u);
}

TEST(CaptureThread, OpensSpecInStartAndReportsBadSpecsThere) {
  CaptureThread bad("file:/nonexistent/faceover/clip.mp4");
  EXPECT_THROW(bad.start(), Error);
  CaptureThread worse("camera0");
  EXPECT_THROW(worse.start(), Error);
}

TEST(CaptureThread, StartTwiceIsAnErrorAndStopIsIdempotent) {
  CaptureThread capture(std::make_unique<ScriptedSource>(0, /*dead=*/true));
  capture.start();
  EXPECT_THROW(capture.start(), Error);
  capture.stop();
  capture.stop();
}

TEST(CaptureThread, FileSpecInLosslessModeDeliversTheWholeClip) {
  const auto path = std::filesystem::temp_directory_path() / ("faceover_ct_" + std::to_string(::getpid()) + ".avi");
  {
    cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(32, 32));
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 20; ++i) writer.write(cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(10 * i)));
  }
  CaptureOptions options;
  options.lossless = true;
  CaptureThread capture("file:" + path.string(), options);
  capture.start();
  EXPECT_EQ(capture.info().width_px, 32);
  uint64_t count = 0;
  while (auto frame = capture.wait_latest(1000ms)) {
    EXPECT_EQ(frame->sequence, count);
    ++count;
  }
  EXPECT_EQ(count, 20u);
  EXPECT_EQ(capture.stats().state, CaptureState::Ended);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace faceover::capture
