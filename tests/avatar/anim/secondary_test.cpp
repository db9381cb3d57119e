#include "faceover/anim/secondary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "faceover/support/error.h"

using namespace faceover::anim;

TEST(AnimBlink, IntervalStatisticsMatchTheConfiguredRate) {
  BlinkConfig c;  // 17 per minute, min 0.8 s
  Blinker b(c, 42);
  const double dt = 1.0 / 25;
  std::vector<double> onsets;
  double prev = 0, t = 0;
  double peak = 0;
  for (int i = 0; i < 25 * 60 * 60; ++i) {  // one hour at 25 fps
    t += dt;
    const double v = b.advance(dt);
    peak = std::max(peak, v);
    if (prev == 0 && v > 0) onsets.push_back(t);
    ASSERT_GE(v, 0.0);
    ASSERT_LE(v, 1.0);
    prev = v;
  }
  ASSERT_GT(onsets.size(), 500u);
  double sum = 0, sum_sq = 0, min_gap = 1e9;
  for (size_t i = 1; i < onsets.size(); ++i) {
    const double g = onsets[i] - onsets[i - 1];
    sum += g;
    sum_sq += g * g;
    min_gap = std::min(min_gap, g);
  }
  const double n = static_cast<double>(onsets.size() - 1);
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  // Exponential above the refractory minimum: mean 60/17 s, sd = mean - min.
  EXPECT_NEAR(mean, 60.0 / 17.0, 0.05 * 60.0 / 17.0);
  EXPECT_NEAR(sd, 60.0 / 17.0 - 0.8, 0.12 * (60.0 / 17.0 - 0.8));
  EXPECT_GE(min_gap, 0.8 - dt);
  EXPECT_NEAR(onsets.size() / 60.0, 17.0, 1.0);  // blinks per minute
  EXPECT_GT(peak, 0.99);                         // eyes do shut
}

TEST(AnimBlink, SeedDeterminesTheSequence) {
  Blinker a(BlinkConfig{}, 1), b(BlinkConfig{}, 1), c(BlinkConfig{}, 2);
  int differ = 0;
  for (int i = 0; i < 25 * 120; ++i) {
    const double va = a.advance(0.04);
    EXPECT_EQ(va, b.advance(0.04));
    if (va != c.advance(0.04)) ++differ;
  }
  EXPECT_GT(differ, 10);
  BlinkConfig bad;
  bad.min_interval_s = 10;
  EXPECT_THROW(Blinker(bad, 1), faceover::Error);
}

namespace {
ChannelFrame tracked_pose(double yaw) {
  ChannelFrame f{};
  f[channel_index(Channel::Yaw)] = yaw;
  f[channel_index(Channel::Au12)] = 1.0;
  return f;
}
}  // namespace

TEST(AnimLossPolicy, HoldThenEaseToIdleThenRecoverWithoutJumps) {
  const LossConfig lc;  // hold 0.5 s, ease 1.0 s, recover 0.3 s
  LossPolicy p(lc);
  IdleMotion idle(IdleConfig{}, 5);
  const double dt = 1.0 / 25;
  const double yaw_tracked = 0.35;  // 20° turned, far from idle
  const ChannelFrame live = tracked_pose(yaw_tracked);
  std::vector<double> yaw, au12;
  double t = 0;
  auto run = [&](int ticks, bool have_live) {
    for (int i = 0; i < ticks; ++i) {
      t += dt;
      const ChannelFrame out = p.step(dt, have_live ? &live : nullptr, idle.at(t));
      yaw.push_back(out[channel_index(Channel::Yaw)]);
      au12.push_back(out[channel_index(Channel::Au12)]);
    }
  };
  run(50, true);   // 2 s tracked (includes the initial recovery from idle)
  const size_t loss_at = yaw.size();
  run(75, false);  // 3 s lost: hold 0.5 s, ease 1 s, then idle
  const size_t recover_at = yaw.size();
  run(50, true);   // tracked again

  // Hold: the first 0.5 s after the loss shows the last tracked pose exactly.
  for (size_t i = loss_at; i < loss_at + 12; ++i) EXPECT_NEAR(yaw[i], yaw_tracked, 1e-12) << i;
  // Idle: after hold + ease the pose is the idle motion (small), AUs neutral.
  EXPECT_LT(std::abs(yaw[recover_at - 1]), IdleConfig{}.yaw_amplitude_rad + 1e-9);
  EXPECT_NEAR(au12[recover_at - 1], 0.0, 1e-12);
  // Back to tracked values after recover_s.
  EXPECT_NEAR(yaw.back(), yaw_tracked, 1e-12);
  EXPECT_NEAR(au12.back(), 1.0, 1e-12);

  // Continuity: the stated bound per tick is |Δfallback| + 1.5·dt/T·|live − fallback|,
  // with |Δfallback| ≤ idle rate·dt + 1.5·dt/ease·|held − idle|.
  const double gap = yaw_tracked + IdleConfig{}.yaw_amplitude_rad;
  const double idle_step = idle.max_rate_per_s() * dt;
  const double bound = idle_step + 1.5 * dt / lc.ease_to_idle_s * gap + 1.5 * dt / lc.recover_s * gap;
  double max_jump = 0;
  for (size_t i = 1; i < yaw.size(); ++i) max_jump = std::max(max_jump, std::abs(yaw[i] - yaw[i - 1]));
  EXPECT_LE(max_jump, bound);
  EXPECT_LT(bound, 0.4 * yaw_tracked);  // the bound is meaningful: a hard switch would jump ≈ yaw_tracked
  std::printf("loss/idle/recovery: max yaw step %.4f rad per tick, bound %.4f\n", max_jump, bound);
  double max_au_jump = 0;
  for (size_t i = 1; i < au12.size(); ++i) max_au_jump = std::max(max_au_jump, std::abs(au12[i] - au12[i - 1]));
  EXPECT_LE(max_au_jump, 1.5 * dt / std::min(lc.ease_to_idle_s, lc.recover_s) + 1e-12);
}

TEST(AnimLossPolicy, FlappingTrackingStaysContinuous) {
  LossPolicy p(LossConfig{0.1, 0.3, 0.2});
  IdleMotion idle(IdleConfig{}, 9);
  const ChannelFrame live = tracked_pose(-0.4);
  const double dt = 0.04;
  double prev = 0, max_jump = 0, t = 0;
  for (int i = 0; i < 400; ++i) {
    t += dt;
    const bool have = (i / 3) % 2 == 0 || (i % 7 == 0);
    const double y = p.step(dt, have ? &live : nullptr, idle.at(t))[channel_index(Channel::Yaw)];
    if (i > 0) max_jump = std::max(max_jump, std::abs(y - prev));
    prev = y;
  }
  const double gap = 0.4 + IdleConfig{}.yaw_amplitude_rad;
  EXPECT_LE(max_jump, idle.max_rate_per_s() * dt + 1.5 * dt / 0.3 * gap + 1.5 * dt / 0.2 * gap);
}

TEST(AnimSecondary, BlinksAndIdleBrowsEvenWithoutTracking) {
  SecondaryBehaviour s(SecondaryConfig{}, 3);
  RegulatedFrame empty;
  empty.late = true;
  double max_blink = 0, max_brow = 0, max_yaw = 0;
  for (int i = 0; i < 25 * 30; ++i) {
    const ChannelFrame f = s.step(0.04, empty);
    max_blink = std::max(max_blink, f[channel_index(Channel::Blink)]);
    max_brow = std::max(max_brow, std::abs(f[channel_index(Channel::Brow)]));
    max_yaw = std::max(max_yaw, std::abs(f[channel_index(Channel::Yaw)]));
    EXPECT_EQ(f[channel_index(Channel::Au26)], 0.0);
  }
  EXPECT_GT(max_blink, 0.99);
  EXPECT_GT(max_brow, 0.02);
  EXPECT_GT(max_yaw, 0.005);
  EXPECT_EQ(s.confidence(), 0.0f);
}
