#include "faceover/capture/spec.h"

#include <gtest/gtest.h>

#include "faceover/support/error.h"

namespace faceover::capture {
namespace {

std::string parse_error(const std::string& text) {
  try {
    SourceSpec::parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(parsed)";
}

TEST(CaptureSpec, ParsesEachKind) {
  const auto gige = SourceSpec::parse("gige:Aravis-Fake-GV01");
  EXPECT_EQ(gige.kind, SourceKind::Gige);
  EXPECT_EQ(gige.target, "Aravis-Fake-GV01");
  EXPECT_EQ(SourceSpec::parse("gige:").target, "");
  const auto v4l2 = SourceSpec::parse("v4l2:/dev/video2");
  EXPECT_EQ(v4l2.kind, SourceKind::V4l2);
  EXPECT_EQ(v4l2.target, "/dev/video2");
  const auto file = SourceSpec::parse("file:clips/frame_%04d.png");
  EXPECT_EQ(file.kind, SourceKind::File);
  EXPECT_EQ(file.target, "clips/frame_%04d.png");
  EXPECT_EQ(file.mode, PlaybackMode::Lockstep);
  EXPECT_FALSE(file.loop);
}

TEST(CaptureSpec, ParsesOptions) {
  const auto spec = SourceSpec::parse("gige:127.0.0.1?width=640&height=480&fps=59.94&format=bayerrg8");
  EXPECT_EQ(spec.target, "127.0.0.1");
  EXPECT_EQ(spec.settings.width_px, 640);
  EXPECT_EQ(spec.settings.height_px, 480);
  EXPECT_DOUBLE_EQ(*spec.settings.fps, 59.94);
  EXPECT_EQ(spec.settings.format, PixelFormat::BayerRG8);
  const auto file = SourceSpec::parse("file:a.mp4?mode=realtime&loop=1");
  EXPECT_EQ(file.mode, PlaybackMode::Realtime);
  EXPECT_TRUE(file.loop);
}

TEST(CaptureSpec, RoundTripsThroughToString) {
  for (const char* text : {"gige:Fake_1?width=320&height=240&fps=30&format=RGB8", "v4l2:/dev/video0?format=MJPEG",
                           "file:x.mp4?mode=realtime&loop=1", "gige:"}) {
    const auto spec = SourceSpec::parse(text);
    EXPECT_EQ(spec.to_string(), text);
    EXPECT_EQ(SourceSpec::parse(spec.to_string()).to_string(), spec.to_string());
  }
}

TEST(CaptureSpec, ErrorsNameThePartThatIsWrong) {
  EXPECT_NE(parse_error("").find("empty"), std::string::npos);
  EXPECT_NE(parse_error("camera0").find("no kind"), std::string::npos);
  EXPECT_NE(parse_error("usb:cam").find("unknown kind 'usb'"), std::string::npos);
  EXPECT_NE(parse_error("v4l2:").find("needs a device path"), std::string::npos);
  EXPECT_NE(parse_error("v4l2:video0").find("not an absolute path"), std::string::npos);
  EXPECT_NE(parse_error("file:").find("needs a path"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?").find("no options"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?width=64&&height=64").find("stray '&'"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?width").find("'width' is not key=value"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?width=").find("'width' has no value"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?width=abc&height=2").find("option 'width'"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?width=0&height=2").find("option 'width'"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?width=64").find("'width' and 'height' must be given together"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?fps=-5").find("option 'fps'"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?fps=25fps").find("'25fps'"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?format=Mono12").find("unknown pixel format 'Mono12'"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?mode=realtime").find("'mode' applies to file sources only"), std::string::npos);
  EXPECT_NE(parse_error("file:a.mp4?mode=fast").find("'fast'"), std::string::npos);
  EXPECT_NE(parse_error("file:a.mp4?format=RGB8").find("'format' does not apply to file"), std::string::npos);
  EXPECT_NE(parse_error("file:a.mp4?loop=2").find("option 'loop'"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?fps=25&fps=30").find("'fps' given twice"), std::string::npos);
  EXPECT_NE(parse_error("gige:x?exposure=100").find("unknown option 'exposure'"), std::string::npos);
  // The whole spec is quoted so the operator sees which of several cameras is wrong.
  EXPECT_NE(parse_error("gige:cam7?fps=0").find("'gige:cam7?fps=0'"), std::string::npos);
}

}  // namespace
}  // namespace faceover::capture

TEST(CaptureSpec, StreamSettingsOverriddenOnlyWhereSet) {
  faceover::capture::StreamSettings base;
  base.width_px = 640;
  base.height_px = 480;
  base.fps = 25.0;
  faceover::capture::StreamSettings change;
  change.height_px = 720;
  change.format = faceover::capture::PixelFormat::BayerRG8;
  const auto out = base.overridden_by(change);
  EXPECT_EQ(out.width_px, 640);
  EXPECT_EQ(out.height_px, 720);
  EXPECT_EQ(out.fps, 25.0);
  EXPECT_EQ(out.format, faceover::capture::PixelFormat::BayerRG8);
  EXPECT_FALSE(base.format.has_value());
}
