#include "faceover/anim/regulator.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

using namespace faceover::anim;

namespace {
TrackSample sample(uint64_t seq, bool found = true) {
  TrackSample s;
  s.found = found;
  s.source_sequence = seq;
  s.source_timestamp_ns = seq * 40'000'000ull;
  return s;
}
}  // namespace

TEST(AnimRegulator, GapsBecomeEmptyFramesAndAreCounted) {
  FrameRegulator r;
  r.push(sample(1));
  auto a = r.tick();
  ASSERT_TRUE(a.sample.has_value());
  EXPECT_EQ(a.sample->source_sequence, 1u);
  auto b = r.tick();  // camera late: nothing new
  EXPECT_FALSE(b.sample.has_value());
  EXPECT_TRUE(b.late);
  EXPECT_FALSE(b.newest.has_value());
  r.push(sample(2, false));  // tracker lost the face
  auto c = r.tick();
  EXPECT_FALSE(c.sample.has_value());
  EXPECT_TRUE(c.lost);
  ASSERT_TRUE(c.newest.has_value());
  EXPECT_EQ(c.newest->source_sequence, 2u);
  const auto s = r.stats();
  EXPECT_EQ(s.ticks, 3u);
  EXPECT_EQ(s.observed, 1u);
  EXPECT_EQ(s.empty_late, 1u);
  EXPECT_EQ(s.empty_lost, 1u);
  EXPECT_EQ(s.empty(), 2u);
}

TEST(AnimRegulator, BurstsKeepTheNewestAndCountTheRest) {
  FrameRegulator r;
  for (uint64_t i = 10; i < 14; ++i) r.push(sample(i));
  auto a = r.tick();
  ASSERT_TRUE(a.sample.has_value());
  EXPECT_EQ(a.sample->source_sequence, 13u);
  EXPECT_FALSE(r.tick().sample.has_value());
  const auto s = r.stats();
  EXPECT_EQ(s.pushed, 4u);
  EXPECT_EQ(s.superseded, 3u);
  EXPECT_EQ(s.observed, 1u);
  EXPECT_EQ(s.empty_late, 1u);
}

TEST(AnimRegulator, PushFromAnotherThreadWhileTicking) {
  FrameRegulator r;
  constexpr uint64_t kPushes = 20000;
  std::thread producer([&] {
    for (uint64_t i = 1; i <= kPushes; ++i) r.push(sample(i));
  });
  uint64_t last = 0;
  uint64_t taken = 0;
  for (int t = 0; t < 200000 && r.stats().pushed < kPushes; ++t) {
    auto f = r.tick();
    if (f.sample) {
      EXPECT_GT(f.sample->source_sequence, last);  // never goes backwards
      last = f.sample->source_sequence;
      ++taken;
    }
  }
  producer.join();
  if (auto f = r.tick(); f.sample) {
    ++taken;
    last = f.sample->source_sequence;
  }
  const auto s = r.stats();
  EXPECT_EQ(s.pushed, kPushes);
  EXPECT_EQ(last, kPushes);  // the newest always arrives
  EXPECT_EQ(s.observed, taken);
  EXPECT_EQ(s.observed + s.superseded, kPushes);  // every push is either taken or superseded
}
