#include "faceover/anim/secondary.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "faceover/support/error.h"

namespace faceover::anim {

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

// ---- Blinker ---------------------------------------------------------------------

Blinker::Blinker(BlinkConfig config, uint64_t seed) : config_(config), rng_(seed) {
  if (!(config_.rate_per_min > 0) || config_.min_interval_s < 0 || !(config_.close_s > 0) ||
      config_.closed_s < 0 || !(config_.open_s > 0))
    throw Error("blink config: rate_per_min, close_s and open_s must be > 0, min_interval_s and closed_s >= 0");
  if (config_.min_interval_s >= mean_interval_s())
    throw Error("blink config: min_interval_s must be below the mean interval 60/rate_per_min");
  if (config_.close_s + config_.closed_s + config_.open_s > config_.min_interval_s)
    throw Error("blink config: a blink (close+closed+open) must fit inside min_interval_s");
  // Start part-way into an interval so that two chains seeded differently desynchronise.
  next_onset_ = draw_interval();
  t_ = std::uniform_real_distribution<double>(0.0, next_onset_)(rng_);
  if (t_ < config_.close_s + config_.closed_s + config_.open_s) t_ = config_.close_s + config_.closed_s + config_.open_s;
}

double Blinker::draw_interval() {
  std::exponential_distribution<double> ex(1.0 / (mean_interval_s() - config_.min_interval_s));
  return config_.min_interval_s + ex(rng_);
}

double Blinker::advance(double dt_s) {
  t_ += dt_s;
  while (t_ >= next_onset_) {
    t_ -= next_onset_;
    next_onset_ = draw_interval();
  }
  const double c = config_.close_s, h = config_.closed_s, o = config_.open_s;
  const double pi = std::numbers::pi;
  if (t_ < c) return 0.5 - 0.5 * std::cos(pi * t_ / c);
  if (t_ < c + h) return 1.0;
  if (t_ < c + h + o) return 0.5 + 0.5 * std::cos(pi * (t_ - c - h) / o);
  return 0.0;
}

// ---- Idle motion -----------------------------------------------------------------

IdleMotion::IdleMotion(IdleConfig config, uint64_t seed) : config_(config), noise_(seed) {
  if (config_.octaves < 1) throw Error("idle config: octaves must be >= 1");
}

ChannelFrame IdleMotion::at(double t) const {
  ChannelFrame f{};
  const int o = config_.octaves;
  // Separate, far-apart stretches of one noise function for each channel.
  f[channel_index(Channel::Yaw)] = config_.yaw_amplitude_rad * noise_.fractal(t * config_.head_frequency_hz + 101.3, o);
  f[channel_index(Channel::Pitch)] = config_.pitch_amplitude_rad * noise_.fractal(t * config_.head_frequency_hz + 211.7, o);
  f[channel_index(Channel::Roll)] = config_.roll_amplitude_rad * noise_.fractal(t * config_.head_frequency_hz + 307.9, o);
  f[channel_index(Channel::Brow)] = config_.brow_amplitude * noise_.fractal(t * config_.brow_frequency_hz + 401.1, o);
  return f;
}

double IdleMotion::max_rate_per_s() const {
  // d/dt of fractal(t f): each octave k contributes amp_k * 2^k * f * slope; normalised by the amplitude sum.
  double num = 0, den = 0, amp = 1, mul = 1;
  for (int k = 0; k < config_.octaves; ++k) {
    num += amp * mul;
    den += amp;
    amp *= 0.5;
    mul *= 2;
  }
  const double octave_gain = num / den;
  const double head = std::max({config_.yaw_amplitude_rad, config_.pitch_amplitude_rad, config_.roll_amplitude_rad}) *
                      config_.head_frequency_hz;
  const double brow = config_.brow_amplitude * config_.brow_frequency_hz;
  return PerlinNoise1D::kMaxSlope * octave_gain * std::max(head, brow);
}

// ---- Loss policy -----------------------------------------------------------------

LossPolicy::LossPolicy(LossConfig config) : config_(config) {
  if (config_.hold_s < 0 || !(config_.ease_to_idle_s > 0) || !(config_.recover_s > 0))
    throw Error("loss config: hold_s must be >= 0, ease_to_idle_s and recover_s > 0");
}

ChannelFrame LossPolicy::step(double dt, const ChannelFrame* live, const ChannelFrame& idle) {
  if (live) {
    if (!tracking_) {
      tracking_ = true;
      recover_u_ = 0;
    }
    recover_u_ = std::min(1.0, recover_u_ + dt / config_.recover_s);
  } else {
    if (tracking_) {
      // Freeze what is on screen; the live weight drops to 0 without a jump.
      tracking_ = false;
      held_ = last_;
      idle_u_ = 0;
      since_loss_s_ = 0;
      recover_u_ = 0;
    }
    since_loss_s_ += dt;
    if (since_loss_s_ > config_.hold_s) idle_u_ = std::min(1.0, idle_u_ + dt / config_.ease_to_idle_s);
  }
  live_weight_ = live ? smoothstep(recover_u_) : 0.0;
  idle_weight_ = smoothstep(idle_u_);
  ChannelFrame out = idle;
  for (size_t i = 0; i < static_cast<size_t>(kChannelCount); ++i) {
    const Channel c = channel_at(i);
    if (c == Channel::Blink || c == Channel::Brow) continue;
    const double fallback = (1 - idle_weight_) * held_[i] + idle_weight_ * idle[i];
    out[i] = live ? live_weight_ * (*live)[i] + (1 - live_weight_) * fallback : fallback;
  }
  last_ = out;
  return out;
}

// ---- Secondary behaviour ---------------------------------------------------------

SecondaryBehaviour::SecondaryBehaviour(SecondaryConfig config, uint64_t seed)
    : config_(config), blinker_(config.blink, seed * 2654435761u + 1), idle_(config.idle, seed * 40503u + 7),
      loss_(config.loss) {}

ChannelFrame SecondaryBehaviour::step(double dt, const RegulatedFrame& frame) {
  t_ += dt;
  ChannelFrame idle = config_.idle_enabled ? idle_.at(t_) : ChannelFrame{};
  ChannelFrame live{};
  const ChannelFrame* live_ptr = nullptr;
  if (frame.sample) {
    const TrackSample& s = *frame.sample;
    live[channel_index(Channel::Yaw)] = s.yaw_rad + config_.head_idle_gain_when_tracked * idle[channel_index(Channel::Yaw)];
    live[channel_index(Channel::Pitch)] = s.pitch_rad + config_.head_idle_gain_when_tracked * idle[channel_index(Channel::Pitch)];
    live[channel_index(Channel::Roll)] = s.roll_rad + config_.head_idle_gain_when_tracked * idle[channel_index(Channel::Roll)];
    for (int a = 0; a < kTrackedAuCount; ++a)
      live[channel_index(au_channel(a))] = std::clamp(static_cast<double>(s.au[static_cast<size_t>(a)]), 0.0, 1.0);
    live_ptr = &live;
    last_confidence_ = s.confidence;
  }
  // Idle for AUs is the neutral face (0); for the head, the Perlin motion.
  ChannelFrame out = loss_.step(dt, live_ptr, idle);
  const double w = loss_.live_weight();
  const double brow_gain = w * config_.brow_idle_gain_when_tracked + (1 - w);
  out[channel_index(Channel::Brow)] = brow_gain * idle[channel_index(Channel::Brow)];
  out[channel_index(Channel::Blink)] = config_.blink_enabled ? blinker_.advance(dt) : 0.0;
  confidence_ = static_cast<float>(last_confidence_ * (w + (1 - w) * (1 - loss_.idle_weight())));
  return out;
}

std::string_view channel_name(Channel c) {
  switch (c) {
    case Channel::Yaw: return "yaw";
    case Channel::Pitch: return "pitch";
    case Channel::Roll: return "roll";
    case Channel::Au2: return "au2";
    case Channel::Au4: return "au4";
    case Channel::Au6: return "au6";
    case Channel::Au9: return "au9";
    case Channel::Au12: return "au12";
    case Channel::Au16: return "au16";
    case Channel::Au20: return "au20";
    case Channel::Au26: return "au26";
    case Channel::Blink: return "blink";
    case Channel::Brow: return "brow";
  }
  return "?";
}

}  // namespace faceover::anim
