// faceover/anim/dynamics.h — natural facial dynamics by FIR filtering (paper §3.2.3).
//
// Each channel (head yaw/pitch/roll, each AU, blink, idle brow) passes through its own
// linear-phase FIR filter with unity DC gain. The taps are a sampled Gaussian designed
// from the channel's 10–90 % rise time T (the onset duration of the facial action):
//   σ = T / 2.563  (a Gaussian step response rises 10→90 % in 2.563 σ),
//   −3 dB bandwidth f_c = 0.1325 / σ = 0.34 / T,
// truncated at ±2.5 σ (then at ±max_latency_frames), built by cv::getGaussianKernel
// and normalised to sum 1. A Gaussian has no overshoot, so a 0/1 detector output is
// eased in and out monotonically and never rings below 0 or above its input; an
// isolated one-frame detection peaks below a sustained one, as the paper intends.
// All channels share one length 2D+1 (shorter kernels are zero-padded), so every
// channel is delayed by exactly D frames and the outputs stay aligned; D is the
// chain's declared latency. Defaults and their sources: docs/animation.md.
//
// Missing samples (NaN) are smoothed over by normalised convolution: the output is
// Σ w_k x_k / Σ w_k over the present samples (unity gain is kept); when the whole
// window is missing the previous output is held. AU channels and the blink are
// clipped to [0, 1], the brow to [-1, 1].
//
// Threading: not thread-safe (host thread). Errors: faceover::Error for a bad config.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "faceover/anim/channels.h"

namespace faceover::anim {

/// Sampled, normalised Gaussian taps, length 2*half_length+1, for a 10–90 % rise time
/// `rise_s` at `fps`. rise_s == 0 gives a pure delay (a single 1 at the centre).
std::vector<double> design_rise_time_taps(double rise_s, double fps, int half_length);
/// Half-length ceil(2.5 σ) in frames for rise_s at fps (0 for rise_s == 0).
int natural_half_length(double rise_s, double fps);

/// One streaming FIR filter with missing-value handling.
class FirFilter {
 public:
  explicit FirFilter(std::vector<double> taps);
  /// Feeds one sample (NaN = missing) and returns the output for the sample delay() ago.
  double push(double x);
  /// Group delay in samples ((length − 1) / 2; the taps are symmetric).
  [[nodiscard]] int delay() const { return static_cast<int>(taps_.size() - 1) / 2; }
  [[nodiscard]] const Eigen::VectorXd& taps() const { return taps_; }
  void reset();

 private:
  Eigen::VectorXd taps_;
  Eigen::VectorXd values_;   // newest first; missing stored as 0
  Eigen::VectorXd present_;  // 1 where present
  double last_ = 0;
  bool has_last_ = false;
};

struct DynamicsConfig {
  /// 10–90 % rise time per channel in seconds (0 = delay only). Order of Channel.
  std::array<double, kChannelCount> rise_s = {
      0.15, 0.15, 0.15,  // yaw, pitch, roll
      0.10, 0.10,        // AU2, AU4: eyebrow flash onset (Grammer et al. 1988)
      0.50,              // AU6: follows the smile onset
      0.30,              // AU9
      0.50,              // AU12: spontaneous smile onset (Schmidt & Cohn 2001; Schmidt et al. 2003)
      0.20, 0.20,        // AU16, AU20: lip movements
      0.15,              // AU26: jaw in speech
      0.0, 0.0,          // blink, brow: synthesised smooth already; delay only
  };
  /// Cap on D, the common half-length (the chain's latency), in frames.
  int max_latency_frames = 6;
};

class Dynamics {
 public:
  Dynamics(const DynamicsConfig& config, double fps);
  /// Filters one frame; returns the filtered frame for the input latency_frames() ago.
  ChannelFrame push(const ChannelFrame& in);
  [[nodiscard]] int latency_frames() const { return latency_; }
  [[nodiscard]] const FirFilter& filter(Channel c) const { return filters_[channel_index(c)]; }

 private:
  std::vector<FirFilter> filters_;
  int latency_ = 0;
};

}  // namespace faceover::anim
