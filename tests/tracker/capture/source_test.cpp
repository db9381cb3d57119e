#include "faceover/capture/source.h"

#include <gtest/gtest.h>

#include "faceover/support/error.h"

namespace faceover::capture {
namespace {

TEST(CaptureSourceOpen, DispatchesOnKindAndPassesParseErrorsThrough) {
  // Each kind reaches its own source, which names itself in its error.
  try {
    Source::open("v4l2:/dev/faceover-missing0");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("v4l2 device"), std::string::npos) << e.what();
  }
  try {
    Source::open("file:/faceover/missing.mp4");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("file source"), std::string::npos) << e.what();
  }
  try {
    Source::open("tcp:1.2.3.4");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown kind 'tcp'"), std::string::npos) << e.what();
  }
}

TEST(CaptureSourceOpen, GigeFakeInterfaceOpensThroughTheSameEntryPoint) {
  auto source = Source::open(SourceSpec::parse("gige:Fake_1"));
  ASSERT_NE(source, nullptr);
  EXPECT_EQ(source->state(), SourceState::Streaming);
  EXPECT_FALSE(source->end_of_stream());
  EXPECT_NE(source->info().description.find("Fake_1"), std::string::npos);
}

TEST(CaptureSourceState, AreDistinct) {
  EXPECT_EQ(source_state_name(SourceState::Streaming), "streaming");
  EXPECT_EQ(source_state_name(SourceState::Lost), "lost");
  EXPECT_EQ(source_state_name(SourceState::Reconnecting), "reconnecting");
  EXPECT_EQ(source_state_name(SourceState::Ended), "ended");
}

}  // namespace
}  // namespace faceover::capture
