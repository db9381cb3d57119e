#include "faceover/anim/dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "faceover/support/error.h"

using namespace faceover::anim;

TEST(AnimDynamics, TapsHaveUnityGainSymmetryAndTheDesignedRiseTime) {
  const double fps = 25;
  for (double rise : {0.1, 0.2, 0.3}) {
    const int h = natural_half_length(rise, fps);
    const auto taps = design_rise_time_taps(rise, fps, h);
    ASSERT_EQ(taps.size(), static_cast<size_t>(2 * h + 1));
    EXPECT_NEAR(std::accumulate(taps.begin(), taps.end(), 0.0), 1.0, 1e-12);
    for (size_t i = 0; i < taps.size(); ++i) EXPECT_NEAR(taps[i], taps[taps.size() - 1 - i], 1e-15);
    // Step response: measure the 10 %..90 % rise in frames by linear interpolation.
    FirFilter f(taps);
    std::vector<double> y;
    for (int i = 0; i < 4 * h + 20; ++i) y.push_back(f.push(i < 10 ? 0.0 : 1.0));
    auto crossing = [&](double level) {
      for (size_t i = 1; i < y.size(); ++i)
        if (y[i - 1] < level && y[i] >= level) return (i - 1) + (level - y[i - 1]) / (y[i] - y[i - 1]);
      return -1.0;
    };
    const double measured_s = (crossing(0.9) - crossing(0.1)) / fps;
    // A sampled, truncated Gaussian: within one frame of the design.
    EXPECT_NEAR(measured_s, rise, 1.0 / fps) << "rise " << rise;
  }
}

TEST(AnimDynamics, ImpulseAndStepResponsesReportTheirDelay) {
  DynamicsConfig c;
  Dynamics d(c, 25);
  const int D = d.latency_frames();
  EXPECT_EQ(D, 6);  // capped by max_latency_frames (the smile channel wants ±12)
  // Impulse on every channel at tick 0: the output peaks at tick D, and the centroid of
  // each impulse response is at D (what "the reported delay equals the measured one" means
  // for a linear-phase filter).
  for (int t = 0; t < 2 * D + 1; ++t) d.push(ChannelFrame{});  // fill the window with present zeros
  std::vector<ChannelFrame> out;
  for (int t = 0; t < 2 * D + 10; ++t) {
    ChannelFrame in{};
    if (t == 0) in.fill(1.0);
    out.push_back(d.push(in));
  }
  for (size_t ch = 0; ch < static_cast<size_t>(kChannelCount); ++ch) {
    double sum = 0, moment = 0, peak = -1;
    int peak_t = -1;
    for (size_t t = 0; t < out.size(); ++t) {
      sum += out[t][ch];
      moment += t * out[t][ch];
      if (out[t][ch] > peak) {
        peak = out[t][ch];
        peak_t = static_cast<int>(t);
      }
    }
    EXPECT_EQ(peak_t, D) << channel_name(channel_at(ch));
    EXPECT_NEAR(moment / sum, D, 1e-9) << channel_name(channel_at(ch));
    EXPECT_NEAR(sum, 1.0, 1e-9) << channel_name(channel_at(ch));  // unity gain
  }
  // Steady state: a constant input comes out unchanged (unity DC gain) on every channel.
  Dynamics e(c, 25);
  ChannelFrame k{};
  k.fill(0.6);
  ChannelFrame y{};
  for (int t = 0; t < 3 * D; ++t) y = e.push(k);
  for (size_t ch = 0; ch < static_cast<size_t>(kChannelCount); ++ch) EXPECT_NEAR(y[ch], 0.6, 1e-12);
}

TEST(AnimDynamics, IsolatedDetectionPeaksBelowASustainedOneAndAusClipAtOne) {
  Dynamics d(DynamicsConfig{}, 25);
  const size_t au12 = channel_index(Channel::Au12);
  const size_t yaw = channel_index(Channel::Yaw);
  // Warm up on zeros so the window is full.
  for (int t = 0; t < 20; ++t) d.push(ChannelFrame{});
  double isolated_peak = 0;
  for (int t = 0; t < 20; ++t) {
    ChannelFrame in{};
    if (t == 0) in[au12] = 1.0;
    isolated_peak = std::max(isolated_peak, d.push(in)[au12]);
  }
  double sustained = 0;
  for (int t = 0; t < 40; ++t) {
    ChannelFrame in{};
    in[au12] = 1.0;
    sustained = d.push(in)[au12];
  }
  EXPECT_LT(isolated_peak, 0.5);  // a single frame of detection is eased, not shown in full
  EXPECT_GT(isolated_peak, 0.05);
  EXPECT_NEAR(sustained, 1.0, 1e-12);
  // Over-range input: AU outputs clip at 1; the head channel is not an AU and does not.
  for (int t = 0; t < 40; ++t) {
    ChannelFrame in{};
    in[au12] = 1.7;
    in[yaw] = 1.7;
    const ChannelFrame o = d.push(in);
    EXPECT_LE(o[au12], 1.0);
    if (t == 39) {
      EXPECT_NEAR(o[yaw], 1.7, 1e-12);
    }
  }
}

TEST(AnimDynamics, MissingValuesAreSmoothedOver) {
  const auto taps = design_rise_time_taps(0.3, 25, natural_half_length(0.3, 25));
  FirFilter f(taps);
  // A ramp with holes: normalised convolution keeps the output on the ramp (a linear
  // signal stays linear under a symmetric kernel) wherever enough samples are present.
  std::vector<double> y;
  for (int i = 0; i < 60; ++i) {
    const bool hole = (i % 5 == 2) || (i >= 30 && i < 33);
    y.push_back(f.push(hole ? kMissing : 0.1 * i));
  }
  const int D = f.delay();
  for (int i = 20; i < 60; ++i) {
    EXPECT_TRUE(std::isfinite(y[static_cast<size_t>(i)]));
    EXPECT_NEAR(y[static_cast<size_t>(i)], 0.1 * (i - D), 0.1) << i;  // within one frame of the ramp
  }
  // All missing: once the whole window is empty the last output is held, never NaN.
  for (int i = 0; i < 2 * D + 1; ++i) EXPECT_TRUE(std::isfinite(f.push(kMissing)));
  const double last = f.push(kMissing);
  for (int i = 0; i < 3 * D; ++i) {
    const double v = f.push(kMissing);
    EXPECT_DOUBLE_EQ(v, last);
  }
  EXPECT_THROW(FirFilter({0.5, 0.5}), faceover::Error);
  EXPECT_THROW(FirFilter({0.2, 0.5, 0.2}), faceover::Error);
  EXPECT_THROW(FirFilter({0.6, 0.1, 0.3}), faceover::Error);
}
